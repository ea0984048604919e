find_package(benchmark REQUIRED)

add_executable(bench_offline bench_offline.cpp)
target_link_libraries(bench_offline PRIVATE coopmmr benchmark::benchmark)
target_compile_definitions(bench_offline PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_offline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(bench_offline)

# The paper's Table 2 against OMPL (1.5 ships no CMake target; its config
# sets OMPL_INCLUDE_DIRS and OMPL_LIBRARIES).
find_package(ompl REQUIRED)
add_executable(table2_path_planners table2_path_planners.cpp)
target_include_directories(table2_path_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(table2_path_planners PRIVATE coopmmr ${OMPL_LIBRARIES})
target_compile_definitions(table2_path_planners PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(table2_path_planners PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(table2_path_planners)

# The online stage's tables: Table 3 and the scaling with team and horizon.
add_executable(nmpc_tables nmpc_tables.cpp)
target_link_libraries(nmpc_tables PRIVATE coopmmr fmt::fmt)
target_compile_definitions(nmpc_tables PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(nmpc_tables PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(nmpc_tables)

# One horizon NLP's evaluation costs (values, Jacobian, Hessian).
add_executable(bench_nlp_eval bench_nlp_eval.cpp)
target_link_libraries(bench_nlp_eval PRIVATE coopmmr benchmark::benchmark)
target_compile_definitions(bench_nlp_eval PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_nlp_eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(bench_nlp_eval)

# Two solver settings on the same horizon programs (the closed loop on one).
add_executable(solver_ab solver_ab.cpp)
target_link_libraries(solver_ab PRIVATE coopmmr fmt::fmt)
target_compile_definitions(solver_ab PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(solver_ab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(solver_ab)

# The larger randomized stress batch (the harness lives with the tests).
if(TARGET coopmmr_checks)
  add_executable(stress stress.cpp)
  target_link_libraries(stress PRIVATE coopmmr_checks CLI11::CLI11)
  set_target_properties(stress PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  coopmmr_warnings(stress)
endif()

# Map import at scale: the navigation2 maps and a drawn 1000 x 1700-cell warehouse.
add_executable(import_map import_map.cpp)
target_link_libraries(import_map PRIVATE coopmmr coopmmr::opencv PNG::PNG fmt::fmt)
target_compile_definitions(import_map PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(import_map PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(import_map)

# The offline stage's scaling with the map, beside OMPL.
add_executable(offline_scaling offline_scaling.cpp)
target_include_directories(offline_scaling SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(offline_scaling PRIVATE coopmmr ${OMPL_LIBRARIES})
set_target_properties(offline_scaling PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(offline_scaling)
