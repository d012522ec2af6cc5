cmake_minimum_required(VERSION 3.25)
project(wolf VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(WOLF_BUILD_TESTS "Build the unit and integration tests" ON)
option(WOLF_BUILD_BENCHMARKS "Build the benchmarks (with the tests)" ON)
option(WOLF_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
set(WOLF_SANITIZE "" CACHE STRING
    "Sanitizers to build everything with, e.g. address,undefined (empty: none)")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS 6 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)

add_compile_options(-Wall -Wextra -Wpedantic)
if(WOLF_SANITIZE)
  # Any finding aborts the process, so a test that trips a sanitizer fails.
  add_compile_options(-fsanitize=${WOLF_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${WOLF_SANITIZE})
endif()

add_subdirectory(lib)
add_subdirectory(apps/wolf)

if(WOLF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WOLF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
