# Tests of reflexplan_collision. Labels: "collision" (fast) and "long" (stress sizes).
set(_collision_tests test_robot_model.cpp test_urdf_errors.cpp test_collision_world.cpp test_sweep.cpp)
foreach(_variant IN ITEMS fast long)
  set(_name test_collision)
  set(_long 0)
  if(_variant STREQUAL "long")
    set(_name test_collision_long)
    set(_long 1)
  endif()
  add_executable(${_name} ${_collision_tests})
  target_link_libraries(${_name} PRIVATE reflexplan_collision GTest::gtest_main)
  target_compile_options(${_name} PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
  target_compile_definitions(${_name} PRIVATE
    REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../.."
    REFLEXPLAN_LONG_TESTS=${_long})
endforeach()
gtest_discover_tests(test_collision PROPERTIES LABELS "collision" DISCOVERY_TIMEOUT 60)
add_test(NAME collision_long COMMAND test_collision_long)
set_tests_properties(collision_long PROPERTIES LABELS "long")

# Allocation counting needs its own binary (it replaces global operator new).
add_executable(test_fk_allocation test_fk_allocation.cpp)
target_link_libraries(test_fk_allocation PRIVATE reflexplan_collision GTest::gtest_main)
target_compile_definitions(test_fk_allocation PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
gtest_discover_tests(test_fk_allocation PROPERTIES LABELS "collision")
