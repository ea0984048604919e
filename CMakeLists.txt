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
option(COOPMMR_FUZZ "Build only the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)
option(COOPMMR_BUILD_PYTHON "Build the Python module (needs pybind11-dev, python3-dev)" ON)

# The Python module links the library into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Where the program lands: the contract fixes build/coopmmr.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)
include(cmake/PrecompiledHeaders.cmake)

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
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(CoopmmrOpenCV REQUIRED)  # map import: contours, morphology, rasters
find_package(PNG REQUIRED)            # map images in and the report's map picture out

if(COOPMMR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COOPMMR_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(src)
  add_subdirectory(fuzz)
  return()
endif()

if(COOPMMR_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(src)
add_subdirectory(apps/coopmmr)
if(COOPMMR_BUILD_PYTHON)
  # Debian's interpreter, whose numpy and pytest the setup installs (not a
  # pyenv or virtualenv python that may be first on PATH).
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()

include(cmake/Install.cmake)
if(COOPMMR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(COOPMMR_BUILD_BENCH)
  add_subdirectory(bench)
endif()
