# ctest KernelIsa.variant_symbols_<id>: fails if the hex8 kernel variant OBJECT (compiled
# for one ISA by cpp/elastoslide/element/hex8_kernel_variant.cpp) exports a symbol whose
# name is not its own, i.e. does not contain its namespaces elastoslide_<ID> /
# elastoslide_eigen_<ID> or its table elastoslide_hex8_kernels_<ID>. Such a symbol (an inline
# function or template instantiation the rest of the library also emits) lets the linker
# hand this ISA's code to baseline callers. Run as cmake -DNM=… -DOBJECT=… -DID=… -P this file.
execute_process(COMMAND ${NM} --defined-only --extern-only ${OBJECT} OUTPUT_VARIABLE listing RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${OBJECT}")
endif()
string(REPLACE "\n" ";" lines "${listing}")
set(own 0)
set(foreign "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F]* *[A-Za-z] +(.+)$")
    set(symbol "${CMAKE_MATCH_1}")
    if(symbol MATCHES "elastoslide_(eigen_|hex8_kernels_)?${ID}")
      math(EXPR own "${own} + 1")
    elseif(symbol MATCHES "^DW\\.ref\\.")
      # The unwinder's pointer to the C++ personality routine (DW.ref.__gxx_personality_v0),
      # emitted where exceptions may pass (the -O1 sanitizer build): data, no code of any ISA.
    else()
      string(APPEND foreign "\n  ${symbol}")
    endif()
  endif()
endforeach()
if(NOT foreign STREQUAL "")
  message(FATAL_ERROR "${OBJECT} exports symbols that are not its own:${foreign}")
endif()
if(own EQUAL 0)
  message(FATAL_ERROR "${OBJECT} exports nothing: not even its table elastoslide_hex8_kernels_${ID}")
endif()
message(STATUS "${OBJECT}: ${own} exported symbols, all its own")
