# arm6 at the origin over a table (top at z = 0.225 m) with a wall standing on it between the start
# (reaching to +y) and the goal (reaching to -y). Format: docs/scenarios.md.
version: 1
name: arm6 over a table
robot:
  urdf: ../robots/arm6.urdf          # limits: ../robots/arm6.limits.yaml beside it, found automatically
world:
  padding: 0.01                      # m
  obstacles:                         # explicit obstacles, ids 0, 1 in the collision world
    - {name: table, shape: box, size: [0.6, 1.2, 0.05], position: [0.6, 0.0, 0.2]}
    - {name: wall, shape: box, size: [0.4, 0.05, 0.5], position: [0.6, 0.0, 0.475]}
start:
  position: {shoulder_pan: 0.5, shoulder_lift: 1.0, elbow: 0.8, wrist_roll: 0.0, wrist_bend: 0.0, flange_roll: 0.0}
goal:
  position: {shoulder_pan: -0.5, shoulder_lift: 1.0, elbow: 0.8, wrist_roll: 0.0, wrist_bend: 0.0, flange_roll: 0.0}
planner:
  name: RRTConnect
  time_budget: 1.0                   # s
  seed: 1
