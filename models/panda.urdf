<?xml version="1.0"?>
<!--
  Franka Emika Panda (7-DOF arm + hand flange), HapticTwin model.

  Kinematic parameters from Franka's published modified-DH (Craig) table:
    i   a_{i-1}   d_i     alpha_{i-1}
    1   0         0.333   0
    2   0         0       -pi/2
    3   0         0.316    pi/2
    4   0.0825    0        pi/2
    5  -0.0825    0.384   -pi/2
    6   0         0        pi/2
    7   0.088     0        pi/2
    flange        0.107    0          (panda_link8)
  Joint i's origin is the DH row Rx(alpha_{i-1}) Tx(a_{i-1}) Tz(d_i), i.e.
  xyz = (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})), rpy = (alpha_{i-1}, 0, 0); every
  joint axis is the joint frame's z axis (FK checked against the DH product). Then panda_hand is rotated
  -pi/4 about z of the flange and panda_handle (the operator's handle, the tip link) is 0.1034 m
  further along z (Franka's hand TCP offset).

  Joint limits (Franka's published limits):
    joint   lower [rad]   upper [rad]   velocity [rad/s]   effort [N m]
    1       -2.8973        2.8973       2.175              87
    2       -1.7628        1.7628       2.175              87
    3       -2.8973        2.8973       2.175              87
    4       -3.0718       -0.0698       2.175              87
    5       -2.8973        2.8973       2.61               12
    6       -0.0175        3.7525       2.61               12
    7       -2.8973        2.8973       2.61               12
  NOTE: q = 0 is the kinematic zero (arm straight up, wrist folded forward/down); it violates the
  joint-4 range. A valid home pose is q = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4).

  Base link: panda_link0. Tip link (single leaf): panda_handle. Units: m, rad, kg.
  Inertials are rough approximations (masses close to published identified values, box-shaped
  inertia tensors); HapticTwin ignores them. Meshes are simple primitives from tools/make_meshes.py.
-->
<robot name="panda">
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="grey"><color rgba="0.25 0.25 0.27 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>

  <link name="panda_link0">
    <!-- base -->
    <inertial>
      <origin xyz="-0.03 0 0.06" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0149" ixy="0" ixz="0" iyy="0.020525" iyz="0" izz="0.025625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link0.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0 0 -0.09" rpy="0 0 0"/>
      <mass value="4.97"/>
      <inertia ixx="0.0281633" ixy="0" ixz="0" iyy="0.0270451" iyz="0" izz="0.0151171"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link1.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.19"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="0 -0.07 0" rpy="0 0 0"/>
      <mass value="0.65"/>
      <inertia ixx="0.00322833" ixy="0" ixz="0" iyy="0.00197708" iyz="0" izz="0.00308208"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link2.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 -0.085 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.17"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.04 0 -0.07" rpy="0 0 0"/>
      <mass value="3.23"/>
      <inertia ixx="0.0153156" ixy="0" ixz="0" iyy="0.0215333" iyz="0" izz="0.0153156"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link3.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.16"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.04 0.05 0" rpy="0 0 0"/>
      <mass value="3.59"/>
      <inertia ixx="0.0170226" ixy="0" ixz="0" iyy="0.0170226" iyz="0" izz="0.0239333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link4.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.0825 0.07 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.14"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <mass value="1.23"/>
      <inertia ixx="0.0076465" ixy="0" ixz="0" iyy="0.0076465" iyz="0" izz="0.0024805"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link5.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.245"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="1.67"/>
      <inertia ixx="0.004008" ixy="0" ixz="0" iyy="0.006513" iyz="0" izz="0.006513"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link6.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="0.74"/>
      <inertia ixx="0.00124567" ixy="0" ixz="0" iyy="0.00124567" iyz="0" izz="0.000999"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link7.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0535" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.107"/></geometry>
    </collision>
  </link>

  <!-- flange (DH d = 0.107) -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8">
    <!-- flange frame -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="3.08333e-06" ixy="0" ixz="0" iyy="3.08333e-06" iyz="0" izz="6e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_link8.stl"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="panda_hand">
    <inertial>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.00273142" ixy="0" ixz="0" iyy="0.000450167" iyz="0" izz="0.00258542"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_hand.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <geometry><box size="0.05 0.2 0.066"/></geometry>
    </collision>
  </link>

  <!-- operator's handle = tip -->
  <joint name="panda_handle_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_handle"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_handle">
    <!-- operator's handle; tip link (0.1034 m from the hand base, Franka's TCP offset) -->
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.33333e-05" ixy="0" ixz="0" iyy="4.33333e-05" iyz="0" izz="2.66667e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/panda/panda_handle.stl"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
