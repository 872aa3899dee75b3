<?xml version="1.0"?>
<!-- A work cell for the built-in Panda (docs/contact.md, "The scene"): a robot-less URDF whose
     root link `cell` is the twin's base frame R (the Panda's panda_link0: z up, x forward).
     Every <collision> is one obstacle, 10 in all: the table top under the tool's reach and 9
     fixtures on and around it. Links hang from the root by fixed joints; lengths in m, angles in
     rad. The meshes are made by tools/make_cell_meshes.py, in their own frames with their bases
     on z = 0. At the Panda's home pose the nearest obstacle is the table top, 0.27 m below the
     hand (tests/test_contact_scenario.cpp asserts no contact there). -->
<robot name="panda_cell">
  <material name="wood"><color rgba="0.72 0.58 0.40 1"/></material>
  <material name="steel"><color rgba="0.60 0.62 0.66 1"/></material>
  <material name="blue"><color rgba="0.20 0.35 0.70 1"/></material>
  <material name="yellow"><color rgba="0.90 0.75 0.10 1"/></material>
  <material name="fence"><color rgba="0.85 0.85 0.80 0.5"/></material>

  <link name="cell"/>

  <!-- 1. The table top: 0.60 x 1.00 x 0.04 m, its top face at z = 0.25 m, from x = 0.18 m
       (clear of the robot's base, radius 0.10 m) to 0.78 m. The scenario pushes the hand onto
       it at (0.31, 0) and slides it 0.15 m along +y. -->
  <joint name="table_joint" type="fixed">
    <parent link="cell"/><child link="table"/>
    <origin xyz="0.48 0 0.23" rpy="0 0 0"/>
  </joint>
  <link name="table">
    <visual><geometry><box size="0.6 1.0 0.04"/></geometry><material name="wood"/></visual>
    <collision><geometry><box size="0.6 1.0 0.04"/></geometry></collision>
  </link>

  <!-- 2. A fixture plate on the table, front left. -->
  <joint name="plate_joint" type="fixed">
    <parent link="cell"/><child link="fixture_plate"/>
    <origin xyz="0.62 -0.30 0.26" rpy="0 0 0"/>
  </joint>
  <link name="fixture_plate">
    <visual><geometry><box size="0.15 0.15 0.02"/></geometry><material name="steel"/></visual>
    <collision><geometry><box size="0.15 0.15 0.02"/></geometry></collision>
  </link>

  <!-- 3. A vise body on the table, front right, turned by 0.3 rad. -->
  <joint name="vise_joint" type="fixed">
    <parent link="cell"/><child link="vise"/>
    <origin xyz="0.64 0.32 0.29" rpy="0 0 0.3"/>
  </joint>
  <link name="vise">
    <visual><geometry><box size="0.12 0.08 0.08"/></geometry><material name="blue"/></visual>
    <collision><geometry><box size="0.12 0.08 0.08"/></geometry></collision>
  </link>

  <!-- 4. A parts bin on the table, near left. -->
  <joint name="bin_joint" type="fixed">
    <parent link="cell"/><child link="parts_bin"/>
    <origin xyz="0.34 -0.38 0.30" rpy="0 0 0"/>
  </joint>
  <link name="parts_bin">
    <visual><geometry><box size="0.14 0.10 0.10"/></geometry><material name="yellow"/></visual>
    <collision><geometry><box size="0.14 0.10 0.10"/></geometry></collision>
  </link>

  <!-- 5. A post standing on the table, far centre: radius 0.02 m, 0.20 m high. -->
  <joint name="post_joint" type="fixed">
    <parent link="cell"/><child link="post"/>
    <origin xyz="0.72 0 0.35" rpy="0 0 0"/>
  </joint>
  <link name="post">
    <visual><geometry><cylinder radius="0.02" length="0.2"/></geometry><material name="steel"/></visual>
    <collision><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>

  <!-- 6. A ball (radius 0.04 m) resting on the table, left of the push. -->
  <joint name="ball_joint" type="fixed">
    <parent link="cell"/><child link="ball"/>
    <origin xyz="0.45 -0.20 0.29" rpy="0 0 0"/>
  </joint>
  <link name="ball">
    <visual><geometry><sphere radius="0.04"/></geometry><material name="yellow"/></visual>
    <collision><geometry><sphere radius="0.04"/></geometry></collision>
  </link>

  <!-- 7. A hexagonal locating puck (STL mesh), right of the slide's end. -->
  <joint name="locator_joint" type="fixed">
    <parent link="cell"/><child link="locator"/>
    <origin xyz="0.48 0.36 0.25" rpy="0 0 0"/>
  </joint>
  <link name="locator">
    <visual><geometry><mesh filename="meshes/cell/locator.stl"/></geometry><material name="steel"/></visual>
    <collision><geometry><mesh filename="meshes/cell/locator.stl"/></geometry></collision>
  </link>

  <!-- 8. A chamfered stop block (COLLADA mesh), far left. -->
  <joint name="stop_joint" type="fixed">
    <parent link="cell"/><child link="stop_block"/>
    <origin xyz="0.60 -0.10 0.25" rpy="0 0 0"/>
  </joint>
  <link name="stop_block">
    <visual><geometry><mesh filename="meshes/cell/stop_block.dae"/></geometry><material name="blue"/></visual>
    <collision><geometry><mesh filename="meshes/cell/stop_block.dae"/></geometry></collision>
  </link>

  <!-- 9. The safety fence behind the robot: a panel 0.02 x 1.40 x 1.20 m at x = -0.45 m. -->
  <joint name="fence_joint" type="fixed">
    <parent link="cell"/><child link="fence"/>
    <origin xyz="-0.45 0 0.60" rpy="0 0 0"/>
  </joint>
  <link name="fence">
    <visual><geometry><box size="0.02 1.4 1.2"/></geometry><material name="fence"/></visual>
    <collision><geometry><box size="0.02 1.4 1.2"/></geometry></collision>
  </link>

  <!-- 10. The controller cabinet beside the robot, on its right (-y). -->
  <joint name="cabinet_joint" type="fixed">
    <parent link="cell"/><child link="cabinet"/>
    <origin xyz="-0.05 -0.60 0.30" rpy="0 0 0"/>
  </joint>
  <link name="cabinet">
    <visual><geometry><box size="0.40 0.25 0.60"/></geometry><material name="steel"/></visual>
    <collision><geometry><box size="0.40 0.25 0.60"/></geometry></collision>
  </link>
</robot>
