# Benchmarks of reflexplan_planner (run from a Release build).
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE reflexplan_planner reflexplan_collision reflexplan_maps benchmark::benchmark)
target_include_directories(bench_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/planner)
target_compile_options(bench_planner PRIVATE -Wno-restrict)
target_compile_definitions(bench_planner PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
