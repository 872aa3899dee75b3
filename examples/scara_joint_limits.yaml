# Joint limits for the built-in SCARA as a ROS joint_limits YAML: its URDF's velocity limits
# lowered for the two arm joints (rad/s), the example's choice (the model is not a real robot's),
# so that the program is retimed where the session swung them fastest. docs/program.md, "The
# limits"; acceleration limits are in examples/panda_joint_limits.yaml.
joint_limits:
  scara_joint1:
    has_velocity_limits: true
    max_velocity: 1.0
  scara_joint2:
    has_velocity_limits: true
    max_velocity: 1.5
