<?xml version="1.0"?>
<robot name="only_visuals">
  <link name="base">
    <visual><geometry><box size="1 1 0.1"/></geometry></visual>
  </link>
  <joint name="lamp_joint" type="fixed"><parent link="base"/><child link="lamp"/></joint>
  <link name="lamp">
    <visual><geometry><sphere radius="0.1"/></geometry></visual>
  </link>
</robot>
