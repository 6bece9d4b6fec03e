# Acceleration and jerk limits for holonomic_base (URDF has none). SI units:
# rad/s^2, rad/s^3 for revolute/continuous joints; m/s^2, m/s^3 for prismatic joints.
# Indoor omnidirectional base.
robot: holonomic_base
joints:
  base_x: {acceleration: 1, jerk: 5}
  base_y: {acceleration: 1, jerk: 5}
  base_yaw: {acceleration: 2, jerk: 10}
