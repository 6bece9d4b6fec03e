# reflexplan_planner: global planning with OMPL in configuration space, milestone velocity
# vectors, OTG time parameterization and validation of the executed trajectory.
find_package(ompl REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost REQUIRED COMPONENTS serialization filesystem system)

add_library(reflexplan_planner
  src/types.cpp
  src/configuration_space.cpp
  src/velocities.cpp
  src/execution.cpp
  src/parameterize.cpp
  src/joint_straightening.cpp
  src/planner.cpp
  src/json.cpp
)
add_library(reflexplan::planner ALIAS reflexplan_planner)
target_include_directories(reflexplan_planner
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${OMPL_INCLUDE_DIRS})
target_link_libraries(reflexplan_planner
  PUBLIC reflexplan_collision reflexplan_otg
  PRIVATE ${OMPL_LIBRARIES} Boost::serialization Boost::filesystem Boost::system nlohmann_json::nlohmann_json)
target_compile_features(reflexplan_planner PUBLIC cxx_std_20)
target_compile_options(reflexplan_planner PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
