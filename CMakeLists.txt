# pipescan: in-pipe inspection from a Ping360 scanning sonar and a Ping1D echosounder.
# Layers, each a library that may use only the ones before it: core, io, pipeline, sim, viz, reports;
# then app/.
cmake_minimum_required(VERSION 3.25)
project(pipescan VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PIPESCAN_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(PIPESCAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PIPESCAN_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(PIPESCAN_TESTS "Build the GoogleTest suites" ON)
option(PIPESCAN_BENCH "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PipescanCompileOptions)
include(PipescanDependencies)

# Where the read-only shared material (paper, real recordings) lives: ../shared from the repo root.
set(PIPESCAN_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Shared read-only material")
set(PIPESCAN_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(pipeline)
add_subdirectory(sim)
add_subdirectory(viz)
add_subdirectory(reports)
add_subdirectory(app)
add_subdirectory(packaging)

if(PIPESCAN_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPESCAN_BENCH)
  add_subdirectory(bench)
endif()
if(PIPESCAN_FUZZ)
  add_subdirectory(fuzz)
endif()
