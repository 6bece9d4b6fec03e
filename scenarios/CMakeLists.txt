# reflexplan_scenarios: planning scenario files (format, loader, validation) and the output of
# `reflexplan plan`; the OTG JSON-lines I/O, plots/CSV, random problem families and the property
# checker; and the `reflexplan` CLI (lands at the top of the build tree).
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)

add_library(reflexplan_scenarios
  src/otg_json.cpp
  src/otg_check.cpp
  src/otg_random.cpp
  src/otg_property.cpp
  src/otg_plot.cpp
  src/scenario.cpp
  src/plan_output.cpp
)
add_library(reflexplan::scenarios ALIAS reflexplan_scenarios)
target_include_directories(reflexplan_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reflexplan_scenarios
  PUBLIC reflexplan::otg reflexplan_planner reflexplan_collision reflexplan_maps
  PRIVATE nlohmann_json::nlohmann_json yaml-cpp)
target_compile_features(reflexplan_scenarios PUBLIC cxx_std_20)
target_compile_options(reflexplan_scenarios PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)

add_executable(reflexplan cli/main.cpp cli/otg_command.cpp cli/soak_command.cpp cli/plan_command.cpp)
target_link_libraries(reflexplan PRIVATE reflexplan_scenarios nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
