<?xml version="1.0"?>
<!-- The same box and sphere as primitives, STL and COLLADA meshes (test_scene). -->
<robot name="mesh_shapes">
  <link name="base">
    <collision name="box"><geometry><box size="0.2 0.1 0.05"/></geometry></collision>
    <collision name="sphere"><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="stl_box_joint" type="fixed"><parent link="base"/><child link="stl_box"/></joint>
  <link name="stl_box">
    <collision><geometry><mesh filename="meshes/box.stl"/></geometry></collision>
  </link>
  <joint name="dae_box_joint" type="fixed"><parent link="base"/><child link="dae_box"/></joint>
  <link name="dae_box">
    <visual><geometry><mesh filename="meshes/box.dae"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/box.dae"/></geometry></collision>
  </link>
  <joint name="stl_sphere_joint" type="fixed"><parent link="base"/><child link="stl_sphere"/></joint>
  <link name="stl_sphere">
    <collision><geometry><mesh filename="meshes/sphere.stl"/></geometry></collision>
  </link>
  <joint name="dae_sphere_joint" type="fixed"><parent link="base"/><child link="dae_sphere"/></joint>
  <link name="dae_sphere">
    <collision><geometry><mesh filename="meshes/sphere.dae"/></geometry></collision>
  </link>
</robot>
