find_package(GTest REQUIRED)
include(GoogleTest)

# Checks and the stress harness without GoogleTest, for tests and bench/.
add_library(coopmmr_checks STATIC support/plan_checks.cpp support/stress.cpp support/route_timing.cpp support/process.cpp support/scratch.cpp)
target_include_directories(coopmmr_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coopmmr_checks PUBLIC coopmmr fmt::fmt)
coopmmr_warnings(coopmmr_checks)

add_library(coopmmr_test_support INTERFACE)
target_link_libraries(coopmmr_test_support INTERFACE coopmmr_checks GTest::gtest)
target_compile_definitions(coopmmr_test_support INTERFACE
  COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COOPMMR_CLI="$<TARGET_FILE:coopmmr_cli>")

file(GLOB_RECURSE COOPMMR_TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/robot/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/global/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/solver/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/nmpc/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/stress/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(coopmmr_tests ${COOPMMR_TEST_SOURCES})
target_link_libraries(coopmmr_tests PRIVATE coopmmr_test_support nlohmann_json::nlohmann_json PkgConfig::CAIRO GTest::gtest_main)
add_dependencies(coopmmr_tests coopmmr_cli)
coopmmr_warnings(coopmmr_tests)
coopmmr_precompile(coopmmr_tests <gtest/gtest.h>)
# Under the sanitizers, the process-lifetime caches of libraries we call
# are not leaks of ours (tests/lsan.supp says which); the CLI the tests
# start inherits the setting.
set(COOPMMR_TEST_ENV "")
if(COOPMMR_SANITIZE)
  set(COOPMMR_TEST_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endif()
gtest_discover_tests(coopmmr_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${COOPMMR_TEST_ENV}")

# The fuzz targets' bodies, replayed on their corpora and past crashes.
include(${PROJECT_SOURCE_DIR}/cmake/FuzzedDataProvider.cmake)
if(COOPMMR_FDP_HEADER)
  add_executable(coopmmr_fuzz_replay fuzz/test_fuzz_replay.cpp ${PROJECT_SOURCE_DIR}/fuzz/targets.cpp)
  target_include_directories(coopmmr_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  target_compile_definitions(coopmmr_fuzz_replay PRIVATE "COOPMMR_FDP_HEADER=\"${COOPMMR_FDP_HEADER}\"")
  target_link_libraries(coopmmr_fuzz_replay PRIVATE coopmmr_test_support GTest::gtest_main)
  coopmmr_warnings(coopmmr_fuzz_replay)
  gtest_discover_tests(coopmmr_fuzz_replay DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
else()
  message(WARNING "clang's FuzzedDataProvider.h not found (libclang-rt-14-dev): the fuzz replay test is not built")
endif()

# The installed package, as a user's CMake project finds it (the Release
# build only: an instrumented library needs instrumented consumers).
if(COOPMMR_BUILD_PYTHON AND NOT COOPMMR_SANITIZE)
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/install_test -DPYTHON=${Python3_EXECUTABLE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_and_consume.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES TIMEOUT 600)
endif()

# The layering, data flowing one way: the solver and geometry include only
# their own headers.
add_test(NAME architecture.solver_includes_only_solver
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DDIRS=src/solver,include/coopmmr/solver
                 -DALLOWED=solver -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
add_test(NAME architecture.geometry_includes_only_geometry
         COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DDIRS=src/geometry,include/coopmmr/geometry
                 -DALLOWED=geometry -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_includes.cmake)
