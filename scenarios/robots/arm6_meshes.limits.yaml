# Acceleration and jerk limits for arm6_meshes (URDF has none). SI units:
# rad/s^2, rad/s^3 for revolute/continuous joints; m/s^2, m/s^3 for prismatic joints.
# Same arm as arm6.urdf.
robot: arm6_meshes
joints:
  shoulder_pan: {acceleration: 6, jerk: 60}
  shoulder_lift: {acceleration: 6, jerk: 60}
  elbow: {acceleration: 8, jerk: 80}
  wrist_roll: {acceleration: 12, jerk: 120}
  wrist_bend: {acceleration: 12, jerk: 120}
  flange_roll: {acceleration: 16, jerk: 160}
