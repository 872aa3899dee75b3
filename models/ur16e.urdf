<?xml version="1.0"?>
<!--
  Universal Robots UR16e (6-DOF), HapticTwin model of the haptic robot.

  Kinematic parameters from UR's published (standard) DH table for the UR16e:
    i   d_i [m]    a_i [m]    alpha_i
    1   0.1807     0           pi/2
    2   0         -0.4784      0
    3   0         -0.36        0
    4   0.17415    0           pi/2
    5   0.11985    0          -pi/2
    6   0.11655    0           0
  FK = prod_i Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). Built directly from the DH rows: since Tz(d)
  commutes with Rz(q), joint i's origin is Tx(a_{i-1}) Rx(alpha_{i-1}) Tz(d_i), i.e.
  xyz = (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})), rpy = (alpha_{i-1}, 0, 0), axis z.
  Link i's frame is DH frame i without its trailing Tx(a_i) Rx(alpha_i) (origin on joint axis i,
  z along joint axis i); for i = 6 that part is the identity, so wrist_3_link and the tip tool0
  coincide EXACTLY with DH frame 6 (the controller's tool flange). base_link = DH frame 0
  (the controller's "Base" frame; note ROS ur_description's base_link is yawed by pi from it).

  Joint limits (chosen): +-2 pi for all joints except the elbow, which is limited to +-pi (the
  usual choice: beyond +-pi the forearm collides with the upper arm).
    joint                 lower     upper     velocity [rad/s]   effort [N m]
    shoulder_pan_joint    -2 pi     2 pi      2.0944 (120 deg/s) 330
    shoulder_lift_joint   -2 pi     2 pi      2.0944 (120 deg/s) 330
    elbow_joint           -pi       pi        3.1416 (180 deg/s) 150
    wrist_1_joint         -2 pi     2 pi      3.1416 (180 deg/s)  54
    wrist_2_joint         -2 pi     2 pi      3.1416 (180 deg/s)  54
    wrist_3_joint         -2 pi     2 pi      3.1416 (180 deg/s)  54

  q = 0: upper arm and forearm stretched horizontally along -x of base_link; tool0 at
  (-0.8384, -0.29070, 0.06085) with the flange facing -y.

  Base link: base_link. Tip link (single leaf): tool0. Units: m, rad, kg.
  Inertials: approximate link masses (HapticTwin ignores them). Meshes from tools/make_meshes.py.
-->
<robot name="ur16e">
  <material name="grey"><color rgba="0.75 0.77 0.8 1"/></material>
  <material name="blue"><color rgba="0.35 0.55 0.8 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0102" ixy="0" ixz="0" iyy="0.0102" iyz="0" izz="0.015"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/base_link.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.09"/></geometry>
    </collision>
  </link>

  <!-- DH row 1: origin = Tx(a0) Rx(alpha0) Tz(d1) -->
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1807" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0944"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.02 -0.02" rpy="0 0 0"/>
      <mass value="7.369"/>
      <inertia ixx="0.0383802" ixy="0" ixz="0" iyy="0.0276337" iyz="0" izz="0.0383802"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/shoulder_link.stl"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- DH row 2: origin = Tx(a1) Rx(alpha1) Tz(d2) -->
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0944"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.24 0 0.176" rpy="0 0 0"/>
      <mass value="10.45"/>
      <inertia ixx="0.0391875" ixy="0" ixz="0" iyy="0.333094" iyz="0" izz="0.333094"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/upper_arm_link.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="-0.2392 0 0.176" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.4784"/></geometry>
    </collision>
  </link>

  <!-- DH row 3: origin = Tx(a2) Rx(alpha2) Tz(d3) -->
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.4784 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.1416"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.18 0 0.04" rpy="0 0 0"/>
      <mass value="4.321"/>
      <inertia ixx="0.0103704" ixy="0" ixz="0" iyy="0.0781021" iyz="0" izz="0.0781021"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/forearm_link.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="-0.18 0 0.039" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.36"/></geometry>
    </collision>
  </link>

  <!-- DH row 4: origin = Tx(a3) Rx(alpha3) Tz(d4) -->
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.36 0 0.17415" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="54" velocity="3.1416"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.02 0" rpy="0 0 0"/>
      <mass value="2.18"/>
      <inertia ixx="0.00443267" ixy="0" ixz="0" iyy="0.00328817" iyz="0" izz="0.0040875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/wrist_1_link.stl"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.005" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
    </collision>
  </link>

  <!-- DH row 5: origin = Tx(a4) Rx(alpha4) Tz(d5) -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.11985 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="54" velocity="3.1416"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.02 0" rpy="0 0 0"/>
      <mass value="2.033"/>
      <inertia ixx="0.00381187" ixy="0" ixz="0" iyy="0.00274455" iyz="0" izz="0.00381187"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/wrist_2_link.stl"/></geometry>
      <material name="blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
    </collision>
  </link>

  <!-- DH row 6: origin = Tx(a5) Rx(alpha5) Tz(d6) -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.11655 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="54" velocity="3.1416"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.907"/>
      <inertia ixx="0.000982583" ixy="0" ixz="0" iyy="0.000982583" iyz="0" izz="0.00122445"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/wrist_3_link.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
    </collision>
  </link>

  <!-- DH row 6 has a6 = 0, alpha6 = 0: tool0 = wrist_3_link frame = DH flange frame -->
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0">
    <!-- tool flange (DH frame 6); tip link -->
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="2.96667e-07" ixy="0" ixz="0" iyy="2.96667e-07" iyz="0" izz="4.26667e-07"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/ur16e/tool0.stl"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
