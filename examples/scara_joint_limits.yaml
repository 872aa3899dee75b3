# Joint limits for the built-in SCARA as a ROS joint_limits YAML: the velocity limits of its URDF
# (rad/s; m/s for the prismatic scara_joint3), lowered for joint 1, and acceleration limits chosen
# for the example (rad/s^2, m/s^2; the model is not a real robot's). docs/program.md, "The limits".
joint_limits:
  scara_joint1:
    has_velocity_limits: true
    max_velocity: 3.0
    has_acceleration_limits: true
    max_acceleration: 20.0
  scara_joint2:
    has_acceleration_limits: true
    max_acceleration: 30.0
  scara_joint3:
    has_acceleration_limits: true
    max_acceleration: 5.0
  scara_joint4:
    has_acceleration_limits: true
    max_acceleration: 100.0
