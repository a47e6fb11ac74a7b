cmake_minimum_required(VERSION 3.18)
project(elastoslide VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ELASTOSLIDE_PYTHON "Build the Python module elastoslide._core" ON)
# Off for `pip install .`: `make test` and `make bench` turn them on for themselves.
option(ELASTOSLIDE_TESTS "Build the GoogleTest suite" OFF)
option(ELASTOSLIDE_BENCH "Build the benchmark binary" OFF)
# Instruction sets (docs/packaging.md). Portable by default, as wheels are: the core is
# compiled for ELASTOSLIDE_ISA_BASELINE and the hex8 kernels once more for each of
# ELASTOSLIDE_KERNEL_ISAS, the fastest the CPU supports chosen at run time
# (element/kernel_isa.hpp). ELASTOSLIDE_NATIVE=ON compiles everything, kernels included,
# for this machine's CPU alone (-march=native).
option(ELASTOSLIDE_NATIVE "Compile for this machine's CPU only (-march=native)" OFF)
set(ELASTOSLIDE_ISA_BASELINE "x86-64-v3" CACHE STRING "ISA of the core (x86-64-v2, x86-64-v3 or x86-64-v4)")
set(ELASTOSLIDE_KERNEL_ISAS "x86-64-v3;x86-64-v4" CACHE STRING "ISAs the hex8 kernels are compiled for, the baseline first")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# Debian's SuiteSparse 5.x ships no CMake config: find the headers and libraries.
find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
foreach(lib cholmod umfpack amd colamd camd ccolamd suitesparseconfig)
  find_library(SUITESPARSE_${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUITESPARSE_LIBRARIES ${SUITESPARSE_${lib}_LIBRARY})
endforeach()

# The band Cholesky (solver/band_cholesky_solver.cpp) calls LAPACK: Debian's is OpenBLAS's.
find_package(LAPACK REQUIRED)

if(ELASTOSLIDE_NATIVE)
  set(ELASTOSLIDE_ISA_BASELINE native)
  set(ELASTOSLIDE_KERNEL_ISAS native)
endif()
list(GET ELASTOSLIDE_KERNEL_ISAS 0 first_kernel_isa)
if(NOT first_kernel_isa STREQUAL ELASTOSLIDE_ISA_BASELINE)
  message(FATAL_ERROR "ELASTOSLIDE_KERNEL_ISAS (${ELASTOSLIDE_KERNEL_ISAS}) must start with the baseline ${ELASTOSLIDE_ISA_BASELINE}")
endif()

# -Wno-maybe-uninitialized: GCC 12 false positives inside Eigen's AVX-512 code (and
# -Wno-uninitialized for the kernels compiled for AVX-512, below).
set(ELASTOSLIDE_WARNINGS -Wall -Wextra -Wno-maybe-uninitialized)
# One layout of Eigen's fixed-size types for every ISA (Eigen aligns them to the widest
# vector it uses unless told): the kernels compiled for AVX-512 take the baseline's objects.
set(ELASTOSLIDE_EIGEN_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=64)

# The hex8 kernels, one object library per ISA (element/hex8_kernel_variant.cpp).
foreach(isa ${ELASTOSLIDE_KERNEL_ISAS})
  string(MAKE_C_IDENTIFIER ${isa} isa_id)
  if(NOT isa MATCHES "^(x86-64-v[234]|native)$")
    message(FATAL_ERROR "ELASTOSLIDE_KERNEL_ISAS: unknown ISA '${isa}' (x86-64-v2, x86-64-v3, x86-64-v4 or native)")
  endif()
  add_library(elastoslide_kernels_${isa_id} OBJECT ${PROJECT_SOURCE_DIR}/cpp/elastoslide/element/hex8_kernel_variant.cpp)
  target_include_directories(elastoslide_kernels_${isa_id} PRIVATE ${PROJECT_SOURCE_DIR}/cpp)
  target_link_libraries(elastoslide_kernels_${isa_id} PRIVATE Eigen3::Eigen)
  target_compile_definitions(elastoslide_kernels_${isa_id} PRIVATE ${ELASTOSLIDE_EIGEN_DEFINITIONS}
                             ELASTOSLIDE_KERNEL_ISA_ID=${isa_id} ELASTOSLIDE_KERNEL_ISA_NAME="${isa}")
  target_compile_options(elastoslide_kernels_${isa_id} PRIVATE ${ELASTOSLIDE_WARNINGS} -Wno-uninitialized -march=${isa})
  list(APPEND KERNEL_OBJECTS $<TARGET_OBJECTS:elastoslide_kernels_${isa_id}>)
  list(APPEND KERNEL_DEFINITIONS ELASTOSLIDE_KERNELS_${isa_id})
endforeach()

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/elastoslide/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "hex8_kernel_variant\\.cpp$")
add_library(elastoslide_core STATIC ${CORE_SOURCES} ${KERNEL_OBJECTS})
target_include_directories(elastoslide_core PUBLIC ${PROJECT_SOURCE_DIR}/cpp ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(elastoslide_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${SUITESPARSE_LIBRARIES} LAPACK::LAPACK)
target_compile_options(elastoslide_core PUBLIC ${ELASTOSLIDE_WARNINGS} -march=${ELASTOSLIDE_ISA_BASELINE})
target_compile_definitions(elastoslide_core PUBLIC ${ELASTOSLIDE_EIGEN_DEFINITIONS})
# What the core reports about itself (build_info.hpp): the version, how it was compiled.
set_source_files_properties(${PROJECT_SOURCE_DIR}/cpp/elastoslide/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "ELASTOSLIDE_VERSION=\"${PROJECT_VERSION}\";ELASTOSLIDE_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";ELASTOSLIDE_ISA_BASELINE=\"${ELASTOSLIDE_ISA_BASELINE}\"")
set_source_files_properties(${PROJECT_SOURCE_DIR}/cpp/elastoslide/element/kernel_isa.cpp PROPERTIES COMPILE_DEFINITIONS
  "${KERNEL_DEFINITIONS}")

if(ELASTOSLIDE_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  # No link-time optimization of the module (pybind11 adds it when this is undefined): the
  # bindings only convert, and their LTO link took a minute of every build.
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
  file(GLOB BINDING_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/bindings/*.cpp)
  pybind11_add_module(_core ${BINDING_SOURCES})
  target_link_libraries(_core PRIVATE elastoslide_core)
  install(TARGETS _core DESTINATION elastoslide)
  # The example configurations ship inside the package: `elastoslide reproduce` runs them.
  file(GLOB PRESETS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.toml)
  install(FILES ${PRESETS} DESTINATION elastoslide/presets)
endif()

if(ELASTOSLIDE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # One executable per test file (test_<name>.cpp -> test_<name>), mirroring the source tree.
  file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/cpp/test_*.cpp)
  foreach(test_source ${TEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_include_directories(${test_name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
    target_link_libraries(${test_name} PRIVATE elastoslide_core GTest::gtest_main)
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
  endforeach()
  # The kernel variants export only names of their own (element/hex8_kernel_variant.cpp).
  foreach(isa ${ELASTOSLIDE_KERNEL_ISAS})
    string(MAKE_C_IDENTIFIER ${isa} isa_id)
    add_test(NAME KernelIsa.variant_symbols_${isa_id}
             COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} -DOBJECT=$<TARGET_OBJECTS:elastoslide_kernels_${isa_id}>
                     -DID=${isa_id} -P ${PROJECT_SOURCE_DIR}/tests/cpp/check_variant_symbols.cmake)
  endforeach()
endif()

if(ELASTOSLIDE_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/bench.cpp)
  # The driver (bench.cpp) and one file a section.
  file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  add_executable(elastoslide_bench ${BENCH_SOURCES})
  target_link_libraries(elastoslide_bench PRIVATE elastoslide_core)
  # The kernel benchmark times the kernel tests' reference element (distorted_element.hpp).
  target_include_directories(elastoslide_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
endif()
