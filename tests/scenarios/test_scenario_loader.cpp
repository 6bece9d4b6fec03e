// The scenario loader: what a valid file gives, and that every kind of bad input is a ScenarioError
// naming the file, the key path and the problem.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <variant>

#include "reflexplan/scenarios/scenario.hpp"
#include "scenario_text.hpp"

namespace {

using namespace reflexplan;
using namespace reflexplan::test;
using scenarios::ScenarioError;

// Replaces the one occurrence of `from` in the valid text (the test fails if there is none).
std::string with(const std::string& from, const std::string& to, std::string text = kValidScenario) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the scenario";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Expected {
  std::string key;
  std::string problem;  // substring of the problem
};

// Parses `text` expecting a ScenarioError at `key` whose problem contains `problem`.
void expect_error(const std::string& text, const Expected& e, const std::filesystem::path& file = kVirtualFile,
                  std::filesystem::path error_file = {}) {
  try {
    scenarios::parse_scenario(text, file);
    ADD_FAILURE() << "no error; expected " << e.key << ": " << e.problem;
  } catch (const ScenarioError& err) {
    if (error_file.empty()) error_file = file;
    EXPECT_EQ(err.file(), error_file.string());
    EXPECT_EQ(err.key(), e.key) << err.what();
    EXPECT_NE(err.problem().find(e.problem), std::string::npos) << err.what();
    const std::string what = err.what();
    EXPECT_NE(what.find(error_file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(e.key.empty() ? "(top level)" : e.key), std::string::npos) << what;
  }
}

TEST(ScenarioLoader, ValidFileGivesEverySection) {
  const scenarios::Scenario s = scenarios::parse_scenario(kValidScenario, kVirtualFile);
  EXPECT_EQ(s.name, "loader test");
  ASSERT_TRUE(s.robot.model);
  EXPECT_EQ(s.model().dof(), 6u);
  EXPECT_EQ(s.robot.urdf, (kSource / "scenarios/robots/arm6.urdf").lexically_normal());
  EXPECT_DOUBLE_EQ(s.world.padding, 0.01);
  EXPECT_EQ(s.world.map.source, scenarios::MapSection::Source::primitives);
  ASSERT_TRUE(s.world.map.tree);
  EXPECT_DOUBLE_EQ(s.world.map.tree->getResolution(), 0.1);
  // The map has the block's voxels: a point inside it is occupied, one far away is not.
  const auto* inside = s.world.map.tree->search(0.0, 0.8, 0.05);
  ASSERT_NE(inside, nullptr);
  EXPECT_TRUE(s.world.map.tree->isNodeOccupied(inside));
  EXPECT_EQ(s.world.map.tree->search(3.0, 3.0, 3.0), nullptr);

  ASSERT_EQ(s.world.obstacles.size(), 3u);
  EXPECT_EQ(s.world.obstacles[0].name, "table");
  const auto* box = std::get_if<maps::Box>(&s.world.obstacles[0].primitive.shape);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->size, (maps::Vec3{0.6, 1.2, 0.05}));
  EXPECT_EQ(s.world.obstacles[0].primitive.pose.position, (maps::Vec3{0.6, 0.0, 0.2}));
  const auto* ball = std::get_if<maps::Sphere>(&s.world.obstacles[1].primitive.shape);
  ASSERT_NE(ball, nullptr);
  EXPECT_DOUBLE_EQ(ball->radius, 0.05);
  const auto* post = std::get_if<maps::Cylinder>(&s.world.obstacles[2].primitive.shape);
  ASSERT_NE(post, nullptr);
  EXPECT_DOUBLE_EQ(post->length, 0.5);
  // rpy [0, 0, pi/4] turns x into (cos 45°, sin 45°).
  const maps::Vec3 x = s.world.obstacles[2].primitive.pose.orientation.rotate({1, 0, 0});
  EXPECT_NEAR(x.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(x.y, std::sqrt(0.5), 1e-12);
  EXPECT_EQ(s.all_primitives().size(), 4u);

  EXPECT_EQ(s.start.position, (std::vector<double>{0.5, 1.0, 0.8, 0.0, 0.0, 0.0}));
  EXPECT_EQ(s.start.velocity, (std::vector<double>{0.1, 0.0, 0.0, 0.0, 0.0, 0.0}));  // unlisted joints: 0
  EXPECT_TRUE(s.start.acceleration.empty());
  EXPECT_EQ(s.goal, (std::vector<double>{-0.5, 1.0, 0.8, 0.0, 0.0, 0.0}));
  EXPECT_EQ(s.planner.planner, "RRTConnect");
  EXPECT_DOUBLE_EQ(s.planner.time_budget, 0.5);
  EXPECT_EQ(s.planner.seed, 7u);
  EXPECT_TRUE(s.planner.bounds.empty());

  // The collision world holds the map and the three obstacles, with the file's or a given padding.
  auto world = scenarios::make_world(s);
  EXPECT_DOUBLE_EQ(world->options().padding, 0.01);
  EXPECT_DOUBLE_EQ(scenarios::make_world(s, 0.0)->options().padding, 0.0);
  EXPECT_FALSE(world->check(s.start.position).collision());
}

TEST(ScenarioLoader, ListAndMappingFormsAgree) {
  const auto a = scenarios::parse_scenario(kValidScenario, kVirtualFile);
  const auto b = scenarios::parse_scenario(with("position: [0.5, 1.0, 0.8, 0.0, 0.0, 0.0]",
                                                "position: {flange_roll: 0, wrist_bend: 0, wrist_roll: 0, elbow: 0.8, "
                                                "shoulder_lift: 1.0, shoulder_pan: 0.5}"),
                                           kVirtualFile);
  EXPECT_EQ(a.start.position, b.start.position);
}

TEST(ScenarioLoader, NumbersAndMultiplesOfPi) {
  using scenarios::parse_number;
  const double pi = std::numbers::pi;
  EXPECT_EQ(parse_number("1.5"), 1.5);
  EXPECT_EQ(parse_number("-2e-3"), -2e-3);
  EXPECT_EQ(parse_number("+4"), 4.0);
  EXPECT_EQ(parse_number("pi"), pi);
  EXPECT_EQ(parse_number("-pi/2"), -pi / 2);
  EXPECT_EQ(parse_number("0.25pi"), 0.25 * pi);
  EXPECT_EQ(parse_number("3*pi/4"), 3 * pi / 4);
  EXPECT_EQ(parse_number(" pi / 2 "), pi / 2);
  for (const char* bad : {"", "x", "1.5m", "pipi", "pi/0", "pi/", "*pi", "--1", "+-1", "1,5", "0x10", "pi2", "2pi*"})
    EXPECT_FALSE(parse_number(bad).has_value()) << bad;
  EXPECT_TRUE(std::isnan(*parse_number(".nan")));
  EXPECT_TRUE(std::isinf(*parse_number("-.inf")));
}

TEST(ScenarioLoader, MissingKeys) {
  expect_error(with("goal:\n  position: {shoulder_pan: -0.5, shoulder_lift: 1.0, elbow: 0.8, wrist_roll: 0, "
                    "wrist_bend: 0, flange_roll: 0}\n",
                    ""),
               {"", "missing key 'goal'"});
  expect_error(with("  urdf: ../robots/arm6.urdf\n", "  limits: ../robots/arm6.limits.yaml\n"),
               {"robot", "missing key 'urdf'"});
  expect_error(with("    - {name: ball, shape: sphere, radius: 0.05,", "    - {name: ball, shape: sphere,"),
               {"world.obstacles[1]", "missing key 'radius'"});
  expect_error(with("flange_roll: 0}", "}"), {"goal.position", "missing joint 'flange_roll'"});
  expect_error(with("    resolution: 0.1\n", ""), {"world.map", "missing key 'file'"});
}

TEST(ScenarioLoader, WrongTypes) {
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "fast"), {"start.position", "expected a list of 6 values"});
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[0.5, 1.0, 0.8, x, 0.0, 0.0]"),
               {"start.position[3]", "expected a number, got 'x'"});
  expect_error(with("time_budget: 0.5", "time_budget: [0.5]"), {"planner.time_budget", "expected a number"});
  expect_error(with("seed: 7", "seed: 1.5"), {"planner.seed", "integer"});
  expect_error(with("seed: 7", "seed: -1"), {"planner.seed", "integer"});
  expect_error(with("seed: 7", "seed: 0"), {"planner.seed", "integer in [1, 4294967295]"});
  expect_error(with("seed: 7", "optimize_path_length: maybe"), {"planner.optimize_path_length", "true or false"});
  expect_error(with("robot:\n  urdf: ../robots/arm6.urdf", "robot: ../robots/arm6.urdf"),
               {"robot", "expected a mapping"});
  expect_error(with("shape: box, size: [0.6, 1.2, 0.05]", "shape: cone, size: [0.6, 1.2, 0.05]"),
               {"world.obstacles[0].shape", "unknown shape 'cone'"});
  expect_error("- a\n- b\n", {"", "a scenario file is a mapping"});
}

TEST(ScenarioLoader, WrongLengthsNameTheDofsAndJoints) {
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[0.5, 1.0, 0.8, 0.0, 0.0]"),
               {"start.position", "expected 6 values"});
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[0.5, 1.0, 0.8, 0.0, 0.0]"),
               {"start.position", "6 DOFs: shoulder_pan, shoulder_lift, elbow, wrist_roll, wrist_bend, flange_roll"});
  expect_error(with("size: [0.6, 1.2, 0.05]", "size: [0.6, 1.2]"), {"world.obstacles[0].size", "expected 3 numbers"});
  expect_error(with("rpy: [0, 0, pi/4]", "rpy: [0, pi/4]"), {"world.obstacles[2].rpy", "expected 3 numbers"});
}

TEST(ScenarioLoader, UnknownKeysAreErrorsWithSuggestions) {
  expect_error(with("planner:\n", "plannr:\n"), {"plannr", "unknown key (did you mean 'planner'?)"});
  expect_error(with("radius: 0.05, position: [0.0, -0.8", "radious: 0.05, position: [0.0, -0.8"),
               {"world.obstacles[1].radious", "did you mean 'radius'?"});
  expect_error(with("radius: 0.05, position: [0.0, -0.8", "radius: 0.05, length: 1, position: [0.0, -0.8"),
               {"world.obstacles[1].length", "a sphere has no length"});
  expect_error(with("{shoulder_pan: -0.5,", "{shoulder_pam: -0.5,"),
               {"goal.position.shoulder_pam", "did you mean 'shoulder_pan'?"});
  expect_error(with("  padding: 0.01\n", "  padding: 0.01\n  colour: red\n"), {"world.colour", "unknown key"});
  expect_error(with("  seed: 7\n", "  seed: 7\n  seed: 8\n"), {"planner.seed", "given twice"});
  expect_error(kValidScenario + "events:\n  - {at: 1.0, add: table}\n", {"events", "not supported yet"});
  expect_error(kValidScenario + "sensors: []\n", {"sensors", "not supported yet"});
  expect_error(with("version: 1", "version: 2"), {"version", "unsupported format version 2"});
}

TEST(ScenarioLoader, UnknownPlanner) {
  expect_error(with("name: RRTConnect", "name: RRTConect"), {"planner.name", "unknown planner 'RRTConect'"});
  expect_error(with("name: RRTConnect", "name: RRTConect"), {"planner.name", "BITstar"});  // lists the known ones
}

TEST(ScenarioLoader, NonFiniteAndOutOfRangeValues) {
  expect_error(with("time_budget: 0.5", "time_budget: .nan"), {"planner.time_budget", "must be finite"});
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[.inf, 1.0, 0.8, 0.0, 0.0, 0.0]"),
               {"start.position[0]", "must be finite"});
  expect_error(with("time_budget: 0.5", "time_budget: -1"), {"planner.time_budget", "must be > 0"});
  expect_error(with("size: [0.6, 1.2, 0.05]", "size: [0.6, -1.2, 0.05]"),
               {"world.obstacles[0].size[1]", "must be > 0"});
  expect_error(with("radius: 0.05, position: [0.0, -0.8", "radius: -0.05, position: [0.0, -0.8"),
               {"world.obstacles[1].radius", "must be > 0"});
  expect_error(with("padding: 0.01", "padding: 0"), {"world.padding", "must be > 0"});
  expect_error(with("resolution: 0.1", "resolution: 0.001"), {"world.map.resolution", "voxels"});
  expect_error(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[4.0, 1.0, 0.8, 0.0, 0.0, 0.0]"),
               {"start.position", "joint 'shoulder_pan' at 4 rad is outside its limits"});
  expect_error(with("seed: 7", "seed: 7\n  bounds: {shoulder_pan: [-5, 5]}"),
               {"planner.bounds.shoulder_pan", "within the joint limits"});
  expect_error(with("seed: 7", "seed: 7\n  bounds: {shoulder_pan: [0.0, 1.0]}"),
               {"goal.position", "outside the sampling bounds"});
  expect_error(with("seed: 7", "seed: 7\n  velocities: {scale: 2}"), {"planner.velocities.scale", "[0, 1]"});
  expect_error(with("rpy: [0, 0, pi/4]", "quaternion: [0, 0, 0, 0]"), {"world.obstacles[2].quaternion", "zero"});
  expect_error(with("rpy: [0, 0, pi/4]", "rpy: [0, 0, 1], quaternion: [1, 0, 0, 0]"),
               {"world.obstacles[2].quaternion", "not both"});
  expect_error(with("name: ball", "name: table"), {"world", "'table' is used twice"});
}

TEST(ScenarioLoader, MissingFilesAreResolvedAgainstTheScenarioFolder) {
  expect_error(with("../robots/arm6.urdf", "../robots/nope.urdf"), {"robot.urdf", "does not exist"});
  expect_error(with("../robots/arm6.urdf", "../robots/nope.urdf"),
               {"robot.urdf", (kSource / "scenarios/robots/nope.urdf").string()});
  expect_error(with("    resolution: 0.1\n", "    file: ../maps/none.bt\n    resolution: 0.1\n"),
               {"world.map.resolution", "not allowed together with 'file'"});
  expect_error(with("  map:\n    resolution: 0.1\n", "  map:\n    file: ../maps/none.bt\n    resolution: 0.1\n"),
               {"world.map.resolution", "not allowed"});
  // The same text elsewhere: the relative URDF path no longer resolves.
  expect_error(kValidScenario, {"robot.urdf", "does not exist"}, kSource / "docs/deeper/test.yaml");
  // A map file that does not exist / is not an OctoMap.
  const std::string no_map = with(
      "  map:\n    resolution: 0.1\n    primitives:\n      - {name: block, shape: box, "
      "size: [0.4, 0.4, 0.1], position: [0.0, 0.8, 0.05]}\n",
      "  map:\n    file: ../maps/none.bt\n");
  expect_error(no_map, {"world.map.file", "does not exist"});
  std::string not_octomap = no_map;
  not_octomap.replace(not_octomap.find("none.bt"), 7, "README.md");
  expect_error(not_octomap, {"world.map.file", "expected an OctoMap file ending in .bt or .ot"});
  // load_scenario on a missing file names it.
  const auto missing = kSource / "scenarios/planning/no-such-scenario.yaml";
  try {
    scenarios::load_scenario(missing);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), missing.string());
    EXPECT_NE(e.problem().find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoader, MalformedYamlNamesTheLine) {
  try {
    scenarios::parse_scenario(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[0.5, 1.0, 0.8"), kVirtualFile);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "");
    EXPECT_NE(e.problem().find("malformed YAML"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  // Errors in valid YAML carry the line of the node at fault (line 16: start.position).
  try {
    scenarios::parse_scenario(with("[0.5, 1.0, 0.8, 0.0, 0.0, 0.0]", "[0.5, 1.0, 0.8, x, 0.0, 0.0]"), kVirtualFile);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 16) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml:16: start.position[3]: "), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoader, ErrorsInAPrimitivesFileNameThatFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("reflexplan-scenario-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto prims = dir / "room.yaml";
  std::ofstream(prims) << "primitives:\n  - {name: wall, shape: box, size: [1, 0, 1], position: [0, 0, 0]}\n";
  const std::string text =
      with("    primitives:\n      - {name: block, shape: box, size: [0.4, 0.4, 0.1], position: [0.0, 0.8, 0.05]}\n",
           "    primitives_file: " + prims.string() + "\n");
  expect_error(text, {"primitives[0].size[1]", "must be > 0"}, kVirtualFile, prims);
  std::ofstream(prims) << "primitives:\n  - {name: wall, shape: box, size: [1, 1, 1], position: [3, 0, 0.5]}\n";
  const auto s = scenarios::parse_scenario(text, kVirtualFile);
  ASSERT_EQ(s.world.map.primitives.size(), 1u);
  EXPECT_EQ(s.world.map.primitives[0].name, "wall");
  std::filesystem::remove_all(dir);
}

}  // namespace
