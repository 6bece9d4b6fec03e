# Acceleration and jerk limits for drone (URDF has none). SI units:
# rad/s^2, rad/s^3 for revolute/continuous joints; m/s^2, m/s^3 for prismatic joints.
# Small quadrotor, 0.5 m across.
robot: drone
joints:
  drone_x: {acceleration: 2, jerk: 10}
  drone_y: {acceleration: 2, jerk: 10}
  drone_z: {acceleration: 1.5, jerk: 8}
  drone_yaw: {acceleration: 3, jerk: 15}
