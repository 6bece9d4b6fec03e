# calculate() on the `ruckig` family distribution at 1, 3 and 7 DOF: mean and worst per call.
add_executable(otg_bench otg_bench.cpp)
target_link_libraries(otg_bench PRIVATE reflexplan::otg reflexplan::scenarios benchmark::benchmark)
set_target_properties(otg_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Two builds of calculate alternated in one process (scripts/otg-ab builds the shared libraries).
add_executable(otg_ab otg_ab.cpp)
target_link_libraries(otg_ab PRIVATE reflexplan::otg reflexplan::scenarios ${CMAKE_DL_LIBS})
set_target_properties(otg_ab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Step 1's time by the path each DOF takes (direction bound's verdicts, cruise or not) and Step 2's:
# which inputs a speed change has to make cheaper. Uses the solver's internal header.
add_executable(otg_cases otg_cases.cpp)
target_link_libraries(otg_cases PRIVATE reflexplan::otg reflexplan::scenarios)
target_include_directories(otg_cases PRIVATE ${CMAKE_SOURCE_DIR}/otg/src)
set_target_properties(otg_cases PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
