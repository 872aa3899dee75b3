<?xml version="1.0"?>
<!-- tests/test_contact_scene_meshes.cpp: one obstacle centred on the origin of R, its top at
     z = 0.05 m (meshes from tools/make_cell_meshes.py). -->
<robot name="box_dae">
  <link name="cell"/>
  <joint name="obstacle_joint" type="fixed">
    <parent link="cell"/><child link="obstacle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="obstacle">
    <collision><geometry><mesh filename="box.dae"/></geometry></collision>
  </link>
</robot>
