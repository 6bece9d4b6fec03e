#pragma once
// Planning scenes on the shipped robots, shared by the planner tests and benchmarks. The scenes
// themselves are the shipped scenario files in scenarios/planning/ (format: docs/scenarios.md),
// loaded with reflexplan_scenarios; this header only turns them into Scene objects.
// All positions in the world frame W (m); configurations in each URDF's q order (m, rad).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/maps/occupancy_map.hpp"
#include "reflexplan/planner/types.hpp"
#include "reflexplan/scenarios/scenario.hpp"

namespace reflexplan::test {

inline const std::filesystem::path kPlannerSource = REFLEXPLAN_SOURCE_DIR;

struct Scene {
  std::string name;
  std::shared_ptr<const collision::RobotModel> model;
  std::unique_ptr<collision::CollisionWorld> world;
  std::vector<maps::Primitive> obstacles;  // the map's primitives, then the explicit obstacles
  std::vector<double> start, goal;
  std::vector<planner::Bounds> bounds;  // sampling bounds (empty = joint limits)
};

inline std::shared_ptr<const collision::RobotModel> load_robot(const std::string& file) {
  return std::make_shared<const collision::RobotModel>(
      collision::RobotModel::from_urdf_file(kPlannerSource / "scenarios/robots" / file));
}

inline collision::CollisionWorldOptions padded(double padding) {
  collision::CollisionWorldOptions o;
  o.padding = padding;
  return o;
}

inline maps::Primitive box(double x, double y, double z, double sx, double sy, double sz) {
  return {maps::Box{{sx, sy, sz}}, maps::Pose::translation(x, y, z)};
}

// The scene of a shipped scenario file (scenarios/planning/FILE); `padding` replaces the file's
// (0 gives the true, unpadded geometry).
inline Scene scenario_scene(const std::string& file, std::optional<double> padding = std::nullopt) {
  const scenarios::Scenario sc = scenarios::load_scenario(kPlannerSource / "scenarios/planning" / file);
  Scene s;
  s.name = sc.name;
  s.model = sc.robot.model;
  s.world = scenarios::make_world(sc, padding);
  s.obstacles = sc.all_primitives();
  s.start = sc.start.position;
  s.goal = sc.goal;
  s.bounds = sc.planner.bounds;
  return s;
}

// arm6 over a table with a wall on it (explicit obstacles 0 table, 1 wall; padding 1 cm).
inline Scene arm_over_table(std::optional<double> padding = std::nullopt) {
  return scenario_scene("arm6-table.yaml", padding);
}

// The holonomic base through the cluttered room (sensed OctoMap from primitives at 5 cm; 2 cm).
inline Scene base_through_room(std::optional<double> padding = std::nullopt) {
  return scenario_scene("base-room.yaml", padding);
}

// The drone along the corridor of the real geb079 OctoMap (padding 3 cm).
inline Scene drone_in_geb079(std::optional<double> padding = std::nullopt) {
  return scenario_scene("drone-geb079.yaml", padding);
}

// The mobile manipulator crossing the room and reaching over a table (explicit obstacle 0; 2 cm).
inline Scene mobile_manipulator_reach(std::optional<double> padding = std::nullopt) {
  return scenario_scene("mobile-manipulator-reach.yaml", padding);
}

// Shipped scene `which`: 0 arm6 over a table, 1 base through the room, 2 drone in geb079, otherwise
// the mobile manipulator (the order of the tests' parameters and the benchmarks' arguments).
inline Scene shipped_scene(int which, std::optional<double> padding = std::nullopt) {
  switch (which) {
    case 0:
      return arm_over_table(padding);
    case 1:
      return base_through_room(padding);
    case 2:
      return drone_in_geb079(padding);
    default:
      return mobile_manipulator_reach(padding);
  }
}

}  // namespace reflexplan::test
