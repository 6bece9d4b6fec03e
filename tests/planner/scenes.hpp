#pragma once
// Planning scenes on the shipped robots, shared by the planner tests and benchmarks.
// All positions in the world frame W (m); configurations in each URDF's q order (m, rad).
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/maps/occupancy_map.hpp"
#include "reflexplan/planner/types.hpp"

namespace reflexplan::test {

inline const std::filesystem::path kPlannerSource = REFLEXPLAN_SOURCE_DIR;

struct Scene {
  std::string name;
  std::shared_ptr<const collision::RobotModel> model;
  std::unique_ptr<collision::CollisionWorld> world;
  std::vector<maps::Primitive> obstacles;  // also in the world (explicit obstacles) or its map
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

// arm6 at the origin over a table (top at z = 0.225 m) with a wall standing on it between the
// start (reaching to +y) and the goal (reaching to -y). Explicit obstacles: 0 table, 1 wall.
inline Scene arm_over_table(double padding = 0.01) {
  Scene s;
  s.name = "arm6 over a table";
  s.model = load_robot("arm6.urdf");
  s.world = std::make_unique<collision::CollisionWorld>(s.model, padded(padding));
  s.obstacles = {box(0.6, 0.0, 0.2, 0.6, 1.2, 0.05), box(0.6, 0.0, 0.475, 0.4, 0.05, 0.5)};
  for (const auto& o : s.obstacles) s.world->add_obstacle(o);
  s.start = {0.5, 1.0, 0.8, 0.0, 0.0, 0.0};
  s.goal = {-0.5, 1.0, 0.8, 0.0, 0.0, 0.0};
  return s;
}

// The room of the base scenes: 10 x 8 m, walls 1 m high, two partition walls and boxes.
inline std::vector<maps::Primitive> cluttered_room() {
  return {
      box(5.0, -0.05, 0.5, 10.2, 0.1, 1.0), box(5.0, 8.05, 0.5, 10.2, 0.1, 1.0),   // south, north walls
      box(-0.05, 4.0, 0.5, 0.1, 8.2, 1.0),  box(10.05, 4.0, 0.5, 0.1, 8.2, 1.0),   // west, east walls
      box(3.0, 2.75, 0.5, 0.1, 5.5, 1.0),                                          // partition from the south
      box(6.5, 5.25, 0.5, 0.1, 5.5, 1.0),                                          // partition from the north
      box(4.6, 1.5, 0.4, 0.8, 0.8, 0.8),    box(5.0, 6.2, 0.4, 1.0, 0.6, 0.8),
      box(8.2, 4.0, 0.4, 0.6, 1.2, 0.8),    box(1.8, 6.0, 0.4, 0.8, 0.8, 0.8),
      box(8.6, 1.4, 0.4, 0.6, 0.6, 0.8),    box(1.5, 3.2, 0.4, 0.6, 1.0, 0.8),
  };
}

// The holonomic base through the cluttered room; the room is the sensed OctoMap (0.05 m voxels).
inline Scene base_through_room(double padding = 0.02) {
  Scene s;
  s.name = "base through a cluttered room";
  s.model = load_robot("base.urdf");
  s.world = std::make_unique<collision::CollisionWorld>(s.model, padded(padding));
  s.obstacles = cluttered_room();
  s.world->set_map(maps::OccupancyMap::from_primitives(s.obstacles, 0.05).share());
  s.start = {1.0, 1.0, 0.0};
  s.goal = {9.0, 7.0, std::numbers::pi / 2};
  s.bounds = {{0.0, 10.0}, {0.0, 8.0}, {}};
  return s;
}

// The drone in the sensed map of Freiburg building 079 (a real laser-scanned OctoMap), along the
// corridor; sampling bounds = the building's box, 0.3 .. 2.5 m high.
inline Scene drone_in_geb079(double padding = 0.03) {
  Scene s;
  s.name = "drone in geb079";
  s.model = load_robot("drone.urdf");
  s.world = std::make_unique<collision::CollisionWorld>(s.model, padded(padding));
  s.world->set_map(maps::OccupancyMap::load(kPlannerSource / "scenarios/maps/geb079.bt").share());
  s.start = {-6.0, -0.25, 1.0, 0.0};
  s.goal = {12.0, -0.25, 1.5, std::numbers::pi};
  s.bounds = {{-8.0, 31.0}, {-7.5, 7.5}, {0.3, 2.5}, {}};
  return s;
}

// The mobile manipulator crossing the cluttered room and reaching over a table by the east wall.
// The room is the sensed OctoMap; the table is explicit obstacle 0.
inline Scene mobile_manipulator_reach(double padding = 0.02) {
  Scene s;
  s.name = "mobile manipulator reaching over a table";
  s.model = load_robot("mobile_manipulator.urdf");
  s.world = std::make_unique<collision::CollisionWorld>(s.model, padded(padding));
  s.obstacles = cluttered_room();
  s.world->set_map(maps::OccupancyMap::from_primitives(s.obstacles, 0.05).share());
  const maps::Primitive table = box(9.55, 6.5, 0.3, 0.8, 1.2, 0.6);
  s.world->add_obstacle(table);
  s.obstacles.push_back(table);
  s.start = {1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  s.goal = {8.4, 6.5, 0.0, 0.0, 1.0, 0.8, 0.0, 0.6, 0.0};
  s.bounds = {{0.0, 10.0}, {0.0, 8.0}, {}, {-2.967, 2.967}, {-1.745, 2.269}, {-2.618, 2.618},
              {-3.316, 3.316}, {-2.094, 2.094}, {-6.283, 6.283}};
  return s;
}

}  // namespace reflexplan::test
