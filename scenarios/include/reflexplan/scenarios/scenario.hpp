#pragma once
/// @file
/// Planning scenarios: a YAML file naming the robot, the world (sensed OctoMap and explicit
/// obstacles), the start state, the goal and the planner options. The format is documented in
/// docs/scenarios.md; the shipped scenarios live in scenarios/planning/.
///
/// Units SI (m, rad, s); every pose and point is in the world frame W (the robot model frame, which
/// is also the map frame); configurations follow the URDF's actuated-joint order
/// (`RobotModel::dof_names()`).
///
/// Loading validates everything it can without planning: YAML syntax, every key (unknown keys are
/// errors, with a suggestion for near misses), types, list lengths (against the robot's DOF count),
/// joint names, finiteness, signs, referenced files (relative paths are resolved against the
/// scenario file's folder), the URDF and limits sidecar (loaded), the sensed map (loaded or built),
/// and the planner options (the same rules as `planner::Planner::plan`). Every failure is a
/// ScenarioError naming the file, the key path (e.g. `start.position[3]`) and what is wrong.

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "reflexplan/collision/collision_world.hpp"
#include "reflexplan/collision/robot_model.hpp"
#include "reflexplan/maps/occupancy_map.hpp"
#include "reflexplan/maps/primitives.hpp"
#include "reflexplan/planner/types.hpp"

namespace reflexplan::scenarios {

/// A scenario (or primitives) file that cannot be used. what() reads
/// "FILE:LINE: KEY: PROBLEM" (LINE omitted when unknown, KEY "(top level)" for the document).
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key, std::string problem, int line = 0);
  const std::string& file() const { return file_; }
  /// Key path in the file, e.g. "world.obstacles[2].size"; empty for the whole document.
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }
  /// 1-based line of the offending node, 0 when unknown.
  int line() const { return line_; }

 private:
  std::string file_, key_, problem_;
  int line_;
};

/// A solid primitive with the name it has in the scenario (unique within the scenario).
struct NamedPrimitive {
  std::string name;
  maps::Primitive primitive;  ///< shape and pose X_WP (m, W)
};

/// `robot:` section.
struct RobotSection {
  std::filesystem::path urdf;                       ///< resolved URDF file
  std::filesystem::path limits;                     ///< resolved sidecar; empty: `<stem>.limits.yaml` if present
  std::vector<std::filesystem::path> package_path;  ///< resolved package:// search roots
  bool load_meshes = true;
  std::shared_ptr<const collision::RobotModel> model;  ///< the loaded robot (never null after loading)
};

/// `world.map:` section: the sensed OctoMap the planner plans against.
struct MapSection {
  enum class Source { none, file, primitives };
  Source source = Source::none;
  std::filesystem::path file;  ///< Source::file: resolved `.bt` / `.ot` file
  double resolution = 0.0;     ///< Source::primitives: voxel edge (m)
  maps::Voxelization voxelization = maps::Voxelization::kTouching;
  std::filesystem::path primitives_file;        ///< resolved, empty if none
  std::vector<NamedPrimitive> primitives;       ///< primitives_file's, then the inline ones
  std::shared_ptr<const octomap::OcTree> tree;  ///< the loaded or built map; null for Source::none
};

/// `world:` section.
struct WorldSection {
  double padding = 0.01;      ///< m, > 0
  double self_padding = 0.0;  ///< m, >= 0
  MapSection map;
  std::vector<NamedPrimitive> obstacles;  ///< explicit obstacles; id in the CollisionWorld = index
};

/// A loaded, validated planning scenario.
struct Scenario {
  std::filesystem::path file;  ///< the scenario file as given
  int version = 1;
  std::string name;  ///< `name`, or the file stem
  std::string description;
  RobotSection robot;
  WorldSection world;
  planner::StartState start;  ///< velocity/acceleration empty when not given (= at rest)
  std::vector<double> goal;
  planner::PlannerOptions planner;

  const collision::RobotModel& model() const { return *robot.model; }
  /// Every primitive of the scenario: the map's primitives, then the explicit obstacles.
  std::vector<maps::Primitive> all_primitives() const;
};

/// Reads and validates a scenario file. Throws ScenarioError, and nothing else, for every problem
/// with the file or anything it references.
Scenario load_scenario(const std::filesystem::path& file);

/// Same, from YAML text; `file` names the source in messages and its folder resolves relative paths
/// (it need not exist).
Scenario parse_scenario(const std::string& yaml, const std::filesystem::path& file);

/// The scenario's collision world: the robot with the world's padding (or `padding` when given,
/// e.g. 0 for the unpadded ground truth), the sensed map, and the explicit obstacles in file order.
std::unique_ptr<collision::CollisionWorld> make_world(const Scenario& scenario,
                                                      std::optional<double> padding = std::nullopt);

/// Reads a number as the format allows it: a YAML number, or a multiple of pi for angles
/// ("pi", "-pi/2", "0.25pi", "3*pi/4"). Empty when `text` is neither.
std::optional<double> parse_number(const std::string& text);

}  // namespace reflexplan::scenarios
