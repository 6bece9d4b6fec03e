# The drone in the sensed map of Freiburg building 079 (a real laser-scanned OctoMap), along the
# corridor, turning half a revolution in yaw; sampling bounds = the building's box, 0.3 .. 2.5 m high.
# Format: docs/scenarios.md.
version: 1
name: drone in geb079
robot:
  urdf: ../robots/drone.urdf         # q = drone_x, drone_y, drone_z (m), drone_yaw (rad, continuous)
world:
  padding: 0.03                      # m
  map:
    file: ../maps/geb079.bt
start:
  position: {drone_x: -6.0, drone_y: -0.25, drone_z: 1.0, drone_yaw: 0.0}
goal:
  position: {drone_x: 12.0, drone_y: -0.25, drone_z: 1.5, drone_yaw: pi}
planner:
  name: RRTConnect
  time_budget: 1.0                   # s
  seed: 1
  bounds: {drone_x: [-8.0, 31.0], drone_y: [-7.5, 7.5], drone_z: [0.3, 2.5]}   # m
