# Tests of the scenario files, their loader and `reflexplan plan` (label "scenarios").
find_package(nlohmann_json 3 REQUIRED)

add_executable(test_scenarios test_scenario_loader.cpp test_scenario_fuzz.cpp test_shipped_scenarios.cpp)
target_link_libraries(test_scenarios PRIVATE reflexplan::scenarios reflexplan_planner nlohmann_json::nlohmann_json
                                             GTest::gtest_main)
target_compile_options(test_scenarios PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
target_compile_definitions(test_scenarios PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(test_scenarios PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
gtest_discover_tests(test_scenarios PROPERTIES LABELS "scenarios" DISCOVERY_TIMEOUT 60)

add_executable(test_plan_cli test_plan_cli.cpp)
target_link_libraries(test_plan_cli PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(test_plan_cli PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
target_compile_definitions(test_plan_cli PRIVATE REFLEXPLAN_CLI="$<TARGET_FILE:reflexplan>"
                                                 REFLEXPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_target_properties(test_plan_cli PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(test_plan_cli reflexplan)
gtest_discover_tests(test_plan_cli PROPERTIES LABELS "scenarios" DISCOVERY_TIMEOUT 60)
