#pragma once
#include <filesystem>
#include <memory>
#include <string>

#include "reflexplan/collision/collision_world.hpp"

namespace reflexplan::test {

inline const std::filesystem::path kSource = REFLEXPLAN_SOURCE_DIR;
inline const std::filesystem::path kRobots = kSource / "scenarios/robots";

// A ball of radius r on virtual prismatic x, y, z joints (limits +-100 m).
inline std::shared_ptr<const collision::RobotModel> ball_robot(double r) {
  const std::string xml = R"(<robot name="ball">
  <link name="world"/><link name="bx"/><link name="by"/>
  <link name="ball"><collision><geometry><sphere radius=")" + std::to_string(r) + R"("/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="world"/><child link="bx"/><axis xyz="1 0 0"/><limit lower="-100" upper="100" velocity="1" effort="1"/></joint>
  <joint name="y" type="prismatic"><parent link="bx"/><child link="by"/><axis xyz="0 1 0"/><limit lower="-100" upper="100" velocity="1" effort="1"/></joint>
  <joint name="z" type="prismatic"><parent link="by"/><child link="ball"/><axis xyz="0 0 1"/><limit lower="-100" upper="100" velocity="1" effort="1"/></joint>
</robot>)";
  return std::make_shared<const collision::RobotModel>(collision::RobotModel::from_urdf_string(xml, {}, "ball"));
}

inline std::shared_ptr<const collision::RobotModel> arm() {
  return std::make_shared<const collision::RobotModel>(collision::RobotModel::from_urdf_file(kRobots / "arm6.urdf"));
}

}  // namespace reflexplan::test
