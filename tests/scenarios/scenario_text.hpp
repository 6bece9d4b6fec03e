#pragma once
// A small valid scenario (arm6, a map of one primitive, three explicit obstacles of every shape),
// read as if it were scenarios/planning/test.yaml so that its relative paths resolve.
#include <filesystem>
#include <string>

namespace reflexplan::test {

inline const std::filesystem::path kSource = REFLEXPLAN_SOURCE_DIR;
inline const std::filesystem::path kVirtualFile = kSource / "scenarios/planning/test.yaml";

inline const std::string kValidScenario = R"(version: 1
name: loader test
robot:
  urdf: ../robots/arm6.urdf
world:
  padding: 0.01
  map:
    resolution: 0.1
    primitives:
      - {name: block, shape: box, size: [0.4, 0.4, 0.1], position: [0.0, 0.8, 0.05]}
  obstacles:
    - {name: table, shape: box, size: [0.6, 1.2, 0.05], position: [0.6, 0.0, 0.2]}
    - {name: ball, shape: sphere, radius: 0.05, position: [0.0, -0.8, 0.3]}
    - {name: post, shape: cylinder, radius: 0.05, length: 0.5, position: [-0.6, 0.0, 0.25], rpy: [0, 0, pi/4]}
start:
  position: [0.5, 1.0, 0.8, 0.0, 0.0, 0.0]
  velocity: {shoulder_pan: 0.1}
goal:
  position: {shoulder_pan: -0.5, shoulder_lift: 1.0, elbow: 0.8, wrist_roll: 0, wrist_bend: 0, flange_roll: 0}
planner:
  name: RRTConnect
  time_budget: 0.5
  seed: 7
)";

}  // namespace reflexplan::test
