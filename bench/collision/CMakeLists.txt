add_executable(bench_collision bench_collision.cpp)
target_link_libraries(bench_collision PRIVATE reflexplan_collision benchmark::benchmark)
target_compile_definitions(bench_collision PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
