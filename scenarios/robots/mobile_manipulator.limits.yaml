# Acceleration and jerk limits for mobile_manipulator (URDF has none). SI units:
# rad/s^2, rad/s^3 for revolute/continuous joints; m/s^2, m/s^3 for prismatic joints.
# The base carrying arm6.
robot: mobile_manipulator
joints:
  base_x: {acceleration: 1, jerk: 5}
  base_y: {acceleration: 1, jerk: 5}
  base_yaw: {acceleration: 2, jerk: 10}
  arm_shoulder_pan: {acceleration: 6, jerk: 60}
  arm_shoulder_lift: {acceleration: 6, jerk: 60}
  arm_elbow: {acceleration: 8, jerk: 80}
  arm_wrist_roll: {acceleration: 12, jerk: 120}
  arm_wrist_bend: {acceleration: 12, jerk: 120}
  arm_flange_roll: {acceleration: 16, jerk: 160}
