# reflexplan_maps: the sensed world (OctoMap maps, primitives, simulated range sensors, shared snapshots).
find_package(octomap REQUIRED)

add_library(reflexplan_maps
  src/geometry.cpp
  src/primitives.cpp
  src/occupancy_map.cpp
  src/octomap_validation.cpp
  src/shared_map.cpp
  src/ground_truth.cpp
  src/sensors.cpp
)
target_include_directories(reflexplan_maps
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(reflexplan_maps PUBLIC ${OCTOMAP_LIBRARIES} Threads::Threads)
target_compile_features(reflexplan_maps PUBLIC cxx_std_20)
