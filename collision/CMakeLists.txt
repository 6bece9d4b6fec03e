# reflexplan_collision: the robot body (URDF model, forward kinematics, collision geometry,
# self/environment collision, clearance, certified sweeps).
find_package(fcl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(assimp REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)

add_library(reflexplan_collision
  src/robot_model.cpp
  src/urdf_reader.cpp
  src/mesh.cpp
  src/package_resolver.cpp
  src/collision_world.cpp
)
target_include_directories(reflexplan_collision
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(reflexplan_collision
  PUBLIC reflexplan_maps fcl Eigen3::Eigen
  PRIVATE ${urdfdom_LIBRARIES} assimp::assimp yaml-cpp PkgConfig::TINYXML)
target_compile_features(reflexplan_collision PUBLIC cxx_std_20)
target_compile_options(reflexplan_collision PRIVATE -Wno-restrict)  # GCC 12 false positive (bug 105651)
