<?xml version="1.0"?>
<robot name="door">
  <link name="frame">
    <collision><geometry><box size="0.1 0.1 2"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="frame"/>
    <child link="door"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" effort="10" velocity="1"/>
  </joint>
  <link name="door">
    <collision><geometry><box size="0.8 0.04 2"/></geometry></collision>
  </link>
</robot>
