<?xml version="1.0"?>
<robot name="open_mesh">
  <link name="base">
    <collision>
      <geometry><mesh filename="meshes/open_box.stl"/></geometry>
    </collision>
  </link>
</robot>
