# Benchmarks of reflexplan_planner (run from a Release build).
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE reflexplan_planner reflexplan_collision reflexplan_maps reflexplan_scenarios
                                            benchmark::benchmark)
target_include_directories(bench_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/planner
                                                   ${CMAKE_CURRENT_SOURCE_DIR}/../../planner/src)
target_compile_options(bench_planner PRIVATE -Wno-restrict)
target_compile_definitions(bench_planner PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")

# Per-seed report (path shape, durations, times) behind the benchmark figures.
add_executable(plan_report plan_report.cpp)
target_link_libraries(plan_report PRIVATE reflexplan_planner reflexplan_collision reflexplan_maps reflexplan_scenarios)
target_include_directories(plan_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/planner
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/../../planner/src)
target_compile_options(plan_report PRIVATE -Wno-restrict)
target_compile_definitions(plan_report PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
