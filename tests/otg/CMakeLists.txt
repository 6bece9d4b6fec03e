# OTG evidence: Ruckig reference problems, property tests, the seed's worked examples, the
# real-time allocation check and the CLI.
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(REFLEXPLAN_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "The shared folder with otg-reference/*.jsonl.gz (for the test labelled long)")

function(reflexplan_otg_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE reflexplan::scenarios reflexplan::otg GTest::gtest GTest::gtest_main
                                        nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
  # Test binaries stay in this folder, not at the top of the build tree.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endfunction()

# Ruckig reference: a 3,000-problem sample in tests/data (all five families), and the whole
# 18,000 from the shared folder as the test labelled long.
reflexplan_otg_test(otg_reference_test reference_test.cpp)
target_compile_definitions(otg_reference_test PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME otg_reference_sample COMMAND otg_reference_test)
set_tests_properties(otg_reference_sample PROPERTIES
  ENVIRONMENT "REFLEXPLAN_OTG_REFERENCE=${CMAKE_SOURCE_DIR}/tests/data/otg-reference-sample.jsonl;REFLEXPLAN_OTG_FAILURES=${CMAKE_CURRENT_BINARY_DIR}/otg-reference-sample-failures.jsonl")
set(reference_files "")
foreach(family ruckig book edge velocity one)
  list(APPEND reference_files "${REFLEXPLAN_SHARED_DIR}/otg-reference/${family}.jsonl.gz")
endforeach()
string(REPLACE ";" ":" reference_files "${reference_files}")
add_test(NAME otg_reference_long COMMAND otg_reference_test)
set_tests_properties(otg_reference_long PROPERTIES LABELS long
  ENVIRONMENT "REFLEXPLAN_OTG_REFERENCE=${reference_files};REFLEXPLAN_OTG_FAILURES=${CMAKE_CURRENT_BINARY_DIR}/otg-reference-long-failures.jsonl")

reflexplan_otg_test(otg_property_test property_test.cpp)
gtest_discover_tests(otg_property_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Input validation: every drawn problem accepted, every single fault rejected and named.
reflexplan_otg_test(otg_input_test input_test.cpp)
gtest_discover_tests(otg_input_test DISCOVERY_TIMEOUT 60)

# The internal polynomial tools of the closed-form Step 1 (otg/src/polynomial.hpp).
reflexplan_otg_test(otg_polynomial_test polynomial_test.cpp)
target_include_directories(otg_polynomial_test PRIVATE ${CMAKE_SOURCE_DIR}/otg/src)
gtest_discover_tests(otg_polynomial_test DISCOVERY_TIMEOUT 60)

reflexplan_otg_test(otg_generator_test generator_test.cpp)
gtest_discover_tests(otg_generator_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

reflexplan_otg_test(otg_seed_examples_test seed_examples_test.cpp)
target_compile_definitions(otg_seed_examples_test PRIVATE REFLEXPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(otg_seed_examples_test DISCOVERY_TIMEOUT 60)

# Replaces the global operator new/delete: its own executable.
reflexplan_otg_test(otg_allocation_test allocation_test.cpp)
gtest_discover_tests(otg_allocation_test DISCOVERY_TIMEOUT 60)

reflexplan_otg_test(otg_cli_test cli_test.cpp)
target_compile_definitions(otg_cli_test PRIVATE REFLEXPLAN_CLI="$<TARGET_FILE:reflexplan>"
                                                REFLEXPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(otg_cli_test reflexplan)
gtest_discover_tests(otg_cli_test DISCOVERY_TIMEOUT 60)
