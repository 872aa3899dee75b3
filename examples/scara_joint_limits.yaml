# Joint limits for the built-in SCARA as a ROS joint_limits YAML (MoveIt's joint_limits.yaml
# form): its URDF's velocity limits lowered for the two arm joints (rad/s), and acceleration
# limits (rad/s^2; m/s^2 for the prismatic scara_joint3), the example's choice (the model is not
# a real robot's), so that the program is retimed where the session swung the arm fastest and
# where it stopped at a joint limit. docs/program.md, "The limits".
joint_limits:
  scara_joint1:
    has_velocity_limits: true
    max_velocity: 1.0
    has_acceleration_limits: true
    max_acceleration: 20.0
  scara_joint2:
    has_velocity_limits: true
    max_velocity: 1.5
    has_acceleration_limits: true
    max_acceleration: 30.0
  scara_joint3:
    has_acceleration_limits: true
    max_acceleration: 5.0
  scara_joint4:
    has_acceleration_limits: true
    max_acceleration: 100.0
