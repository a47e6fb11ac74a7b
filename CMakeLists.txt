cmake_minimum_required(VERSION 3.18)
project(elastoslide VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ELASTOSLIDE_PYTHON "Build the Python module elastoslide._core" ON)
option(ELASTOSLIDE_TESTS "Build the GoogleTest suite" ON)
option(ELASTOSLIDE_BENCH "Build the benchmark binary" ON)
option(ELASTOSLIDE_NATIVE "Compile for this machine's CPU (-march=native)" ON)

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

file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cpp/elastoslide/*.cpp)
add_library(elastoslide_core STATIC ${CORE_SOURCES})
target_include_directories(elastoslide_core PUBLIC ${PROJECT_SOURCE_DIR}/cpp ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(elastoslide_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX ${SUITESPARSE_LIBRARIES} LAPACK::LAPACK)
# -Wno-maybe-uninitialized: GCC 12 false positives inside Eigen's AVX-512 code.
target_compile_options(elastoslide_core PUBLIC -Wall -Wextra -Wno-maybe-uninitialized)
if(ELASTOSLIDE_NATIVE)
  target_compile_options(elastoslide_core PUBLIC -march=native)
endif()

if(ELASTOSLIDE_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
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
endif()

if(ELASTOSLIDE_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/bench.cpp)
  add_executable(elastoslide_bench ${PROJECT_SOURCE_DIR}/bench/bench.cpp)
  target_link_libraries(elastoslide_bench PRIVATE elastoslide_core)
  # The kernel benchmark times the kernel tests' reference element (distorted_element.hpp).
  target_include_directories(elastoslide_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/cpp)
endif()
