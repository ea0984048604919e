cmake_minimum_required(VERSION 3.20)
project(coopmmr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(COOPMMR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COOPMMR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COOPMMR_BUILD_BENCH "Build the Google Benchmark programs (needs OMPL)" ON)

# Where the program lands: the contract fixes build/coopmmr.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_subdirectory(src)
add_subdirectory(apps/coopmmr)

if(COOPMMR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(COOPMMR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
