<?xml version="1.0"?>
<robot name="negative_size">
  <link name="base">
    <collision>
      <geometry><box size="0.5 -0.2 0.1"/></geometry>
    </collision>
  </link>
</robot>
