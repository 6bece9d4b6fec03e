# The holonomic base through the cluttered room; the room is the sensed OctoMap (0.05 m voxels).
# Format: docs/scenarios.md.
version: 1
name: base through a cluttered room
robot:
  urdf: ../robots/base.urdf          # q = base_x (m), base_y (m), base_yaw (rad, continuous)
world:
  padding: 0.02                      # m
  map:
    resolution: 0.05                 # m
    primitives_file: ../maps/cluttered-room.yaml
start:
  position: {base_x: 1.0, base_y: 1.0, base_yaw: 0.0}
goal:
  position: {base_x: 9.0, base_y: 7.0, base_yaw: pi/2}
planner:
  name: RRTConnect
  time_budget: 1.0                   # s
  seed: 1
  bounds: {base_x: [0.0, 10.0], base_y: [0.0, 8.0]}   # m; the room (base_yaw is continuous)
