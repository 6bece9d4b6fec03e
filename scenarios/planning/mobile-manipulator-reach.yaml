# The mobile manipulator crossing the cluttered room and reaching over a table by the east wall.
# The room is the sensed OctoMap (0.05 m voxels); the table is explicit obstacle 0.
# Format: docs/scenarios.md.
version: 1
name: mobile manipulator reaching over a table
robot:
  urdf: ../robots/mobile_manipulator.urdf   # base_x, base_y (m), base_yaw (rad), arm_* (rad)
world:
  padding: 0.02                      # m
  map:
    resolution: 0.05                 # m
    primitives_file: ../maps/cluttered-room.yaml
  obstacles:
    - {name: table, shape: box, size: [0.8, 1.2, 0.6], position: [9.55, 6.5, 0.3]}
start:
  position: {base_x: 1.0, base_y: 1.0, base_yaw: 0.0, arm_shoulder_pan: 0.0, arm_shoulder_lift: 0.0,
             arm_elbow: 0.0, arm_wrist_roll: 0.0, arm_wrist_bend: 0.0, arm_flange_roll: 0.0}
goal:
  position: {base_x: 8.4, base_y: 6.5, base_yaw: 0.0, arm_shoulder_pan: 0.0, arm_shoulder_lift: 1.0,
             arm_elbow: 0.8, arm_wrist_roll: 0.0, arm_wrist_bend: 0.6, arm_flange_roll: 0.0}
planner:
  name: RRTConnect
  time_budget: 5.0                   # s (wall clock; typically 0.3 s, stops at the first solution)
  seed: 1
  # m; the room. Joints not listed sample within their joint limits (the arm); base_yaw is continuous.
  bounds: {base_x: [0.0, 10.0], base_y: [0.0, 8.0]}
