cmake_minimum_required(VERSION 3.25)
project(wmr VERSION 0.1.0 DESCRIPTION "Control of wheeled mobile robots over DDS" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(WMR_BUILD_TESTS "Build the tests" ON)
option(WMR_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(WMR_BUILD_FUZZERS "Build the fuzz targets with libFuzzer (clang; the fuzz preset)" OFF)

# Every executable lands in build/<preset>/bin, where tools/wmr finds it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WmrWarnings)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(WMR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(WMR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(libs)
add_subdirectory(components)
add_subdirectory(tools)
add_subdirectory(fuzz)
if(WMR_BUILD_TESTS)
  add_subdirectory(tests)
  include(WmrFormatCheck)
endif()
