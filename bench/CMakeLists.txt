find_package(benchmark REQUIRED)

add_executable(bench_offline bench_offline.cpp)
target_link_libraries(bench_offline PRIVATE coopmmr benchmark::benchmark)
target_compile_definitions(bench_offline PRIVATE COOPMMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_offline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
coopmmr_warnings(bench_offline)
