# Tests of reflexplan_planner (label "planner").
add_executable(test_planner test_planner.cpp test_planner_cases.cpp)
# The scenes come from the shipped scenario files (scenes.hpp loads them with reflexplan_scenarios).
target_link_libraries(test_planner PRIVATE reflexplan_planner reflexplan_collision reflexplan_maps reflexplan_scenarios
                                           GTest::gtest_main)
# Internal helpers with their own tests (joint_straightening.hpp).
target_include_directories(test_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../planner/src)
target_compile_options(test_planner PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
target_compile_definitions(test_planner PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
gtest_discover_tests(test_planner PROPERTIES LABELS "planner" DISCOVERY_TIMEOUT 60)
