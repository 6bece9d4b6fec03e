# Tests of reflexplan_maps. Labels: "maps" (fast, default CI) and "long" (stress runs).
add_executable(test_maps
  test_primitives.cpp
  test_occupancy_map.cpp
  test_shared_map.cpp
  test_sensors.cpp)
target_link_libraries(test_maps PRIVATE reflexplan_maps GTest::gtest_main)
target_compile_definitions(test_maps PRIVATE
  REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  REFLEXPLAN_LONG_TESTS=0)
gtest_discover_tests(test_maps PROPERTIES LABELS "maps" DISCOVERY_TIMEOUT 60)

# The same suites with the stress sizes switched on (many more random cases, longer concurrency).
add_executable(test_maps_long test_primitives.cpp test_occupancy_map.cpp test_shared_map.cpp)
target_link_libraries(test_maps_long PRIVATE reflexplan_maps GTest::gtest_main)
target_compile_definitions(test_maps_long PRIVATE
  REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
  REFLEXPLAN_LONG_TESTS=1)
add_test(NAME maps_long COMMAND test_maps_long)
set_tests_properties(maps_long PROPERTIES LABELS "long")
