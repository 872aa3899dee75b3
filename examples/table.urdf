<?xml version="1.0"?>
<!-- A work cell of one table for the built-in Panda (docs/contact.md): a box 1 m x 0.6 m x 0.05 m
     whose top is 0.2 m above the Panda's base frame R, in front of the robot (x from 0.15 m to
     1.15 m), within its reach. Run it with
       ./build/bin/haptictwin-run --scene examples/table.urdf -o table.csv -->
<robot name="table">
  <link name="cell"/>
  <link name="table">
    <visual>
      <geometry><box size="1 0.6 0.05"/></geometry>
    </visual>
    <collision>
      <geometry><box size="1 0.6 0.05"/></geometry>
    </collision>
  </link>
  <joint name="cell_to_table" type="fixed">
    <parent link="cell"/>
    <child link="table"/>
    <origin xyz="0.65 0 0.175" rpy="0 0 0"/>
  </joint>
</robot>
