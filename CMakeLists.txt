cmake_minimum_required(VERSION 3.25)
project(handpose VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time continuous pose recovery of human hands from depth images")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HANDPOSE_WERROR "Treat compiler warnings as errors" OFF)
option(HANDPOSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HANDPOSE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HANDPOSE_BUILD_TOOLS "Build the command-line tools" ON)
option(HANDPOSE_BUILD_BENCHMARKS "Build the Google Benchmark programs (benchmarks/)" ON)
set(HANDPOSE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Reference data read in place by tests and benchmarks (../shared/data)")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(HandposeDependencies)
include(HandposeHelpers)

add_subdirectory(libhandpose)
if(HANDPOSE_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(HANDPOSE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(HANDPOSE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(HandposePackage)
