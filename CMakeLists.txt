cmake_minimum_required(VERSION 3.25)
project(FAST VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Free-fall Analysis and Simulation Tool")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(FAST_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FAST_BUILD_TESTS "Build the test suite" ON)
option(FAST_BUILD_BENCH "Build the benchmarks" ON)
option(FAST_UNIT_ONLY "Build only the libraries and unit tests (sanitizer builds)" OFF)
# The libFuzzer harnesses of bench/fuzz (clang only: -DCMAKE_CXX_COMPILER=clang++; bench/fuzz/run.sh).
option(FAST_FUZZ "Build the libFuzzer harnesses, every library instrumented for them (clang)" OFF)

include(cmake/FastDependencies.cmake)
include(cmake/FastTargets.cmake)
include(cmake/FastVersion.cmake)

# Libraries, in dependency order (each may only use those above it; see docs/architecture.md).
foreach(module core mesh dynamics manikin flow aero report gui)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

if(NOT FAST_UNIT_ONLY)
  add_subdirectory(apps/fast)
  if(EXISTS ${PROJECT_SOURCE_DIR}/apps/fast-flow/CMakeLists.txt)
    add_subdirectory(apps/fast-flow)
  endif()
  if(FAST_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  endif()
endif()

if(FAST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The fuzz harnesses: libFuzzer executables with FAST_FUZZ, and (with the tests) their corpora
# replayed as `unit` tests by the normal compiler.
if(FAST_FUZZ OR FAST_BUILD_TESTS)
  add_subdirectory(bench/fuzz)
endif()
