# calculate() on the `ruckig` family distribution at 1, 3 and 7 DOF: mean and worst per call.
add_executable(otg_bench otg_bench.cpp)
target_link_libraries(otg_bench PRIVATE reflexplan::otg reflexplan::scenarios benchmark::benchmark)
set_target_properties(otg_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
