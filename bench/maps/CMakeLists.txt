add_executable(bench_maps bench_maps.cpp)
target_link_libraries(bench_maps PRIVATE reflexplan_maps benchmark::benchmark)
target_compile_definitions(bench_maps PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
