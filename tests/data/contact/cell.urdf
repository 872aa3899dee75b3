<?xml version="1.0"?>
<!-- A small work cell for test_scene: a table, a link with two collisions, mesh obstacles. -->
<robot name="test_cell">
  <link name="world"/>

  <joint name="table_joint" type="fixed">
    <parent link="world"/>
    <child link="table"/>
    <origin xyz="0.5 0 0.2" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="table">
    <visual>
      <origin xyz="0 0 -0.02"/>
      <geometry><box size="1.2 0.8 0.04"/></geometry>
      <material name="wood"><color rgba="0.6 0.4 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02"/>
      <geometry><box size="1.2 0.8 0.04"/></geometry>
    </collision>
  </link>

  <joint name="fixtures_joint" type="fixed">
    <parent link="table"/>
    <child link="fixtures"/>
    <origin xyz="0.1 0.2 0"/>
  </joint>
  <link name="fixtures">
    <collision name="post">
      <origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.02" length="0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.2 0 0.05"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <joint name="stl_box_joint" type="fixed">
    <parent link="world"/>
    <child link="stl_box"/>
    <origin xyz="0 0.6 0.025"/>
  </joint>
  <link name="stl_box">
    <collision>
      <geometry><mesh filename="meshes/box.stl"/></geometry>
    </collision>
  </link>

  <joint name="dae_sphere_joint" type="fixed">
    <parent link="world"/>
    <child link="dae_sphere"/>
    <origin xyz="0 -0.6 0.1"/>
  </joint>
  <link name="dae_sphere">
    <visual>
      <geometry><mesh filename="meshes/sphere.dae" scale="2 2 2"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/sphere.dae" scale="2 2 2"/></geometry>
    </collision>
  </link>
</robot>
