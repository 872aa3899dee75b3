<?xml version="1.0"?>
<!--
  Generic 4-axis SCARA (RRPR), HapticTwin model. Not a specific vendor's robot: proportions and
  ranges chosen to resemble a medium industrial SCARA (0.4 m + 0.3 m arms, 0.2 m Z stroke).

  Kinematics (all revolute axes vertical, +z up):
    scara_base   -> scara_joint1 at (0, 0, 0.40)   revolute  about +z  (shoulder, column height 0.40 m)
    scara_link1  -> scara_joint2 at (0.40, 0, 0)   revolute  about +z  (elbow; link1 length 0.40 m)
    scara_link2  -> scara_joint3 at (0.30, 0, 0)   PRISMATIC along -z  (quill; link2 length 0.30 m;
                                                              q3 > 0 moves the quill DOWN)
    scara_link3  -> scara_joint4 at (0, 0, -0.15)  revolute  about +z  (tool roll at the quill's lower end)
    scara_link4  -> scara_tool_joint (fixed) at (0, 0, -0.05)  (tool tip 0.05 m below the roll flange)

  Joint limits:
    joint          type       lower     upper    unit   effort        velocity
    scara_joint1   revolute   -2.6      2.6      rad    150 N m       6.0 rad/s
    scara_joint2   revolute   -2.5      2.5      rad     80 N m       7.0 rad/s
    scara_joint3   prismatic   0.0      0.20     m      300 N         1.1 m/s
    scara_joint4   revolute   -3.14     3.14     rad     10 N m      25.0 rad/s

  q = 0: both arms stretched along +x, quill fully up; the tool tip is at (0.70, 0, 0.20).
  SINGULARITY: q2 = 0 (arm stretched, reach 0.70 m); also q2 = +-pi (folded) which is outside the
  limits. Near q2 = 0 the planar Jacobian loses rank (no radial motion).

  Base link: scara_base. Tip link (single leaf): scara_tool. Units: m, rad, kg.
  Inertials are rough approximations (HapticTwin ignores them). Meshes from tools/make_meshes.py.
-->
<robot name="scara">
  <material name="white"><color rgba="0.9 0.9 0.88 1"/></material>
  <material name="grey"><color rgba="0.3 0.3 0.32 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>

  <link name="scara_base">
    <inertial>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.366" ixy="0" ixz="0" iyy="0.366" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_base.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.18" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.36"/></geometry>
    </collision>
  </link>

  <joint name="scara_joint1" type="revolute">
    <parent link="scara_base"/>
    <child link="scara_link1"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="150" velocity="6"/>
  </joint>
  <link name="scara_link1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0173333" ixy="0" ixz="0" iyy="0.157867" iyz="0" izz="0.166667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_link1.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.12 0.08"/></geometry>
    </collision>
  </link>

  <!-- singular at q2 = 0 (arm stretched) -->
  <joint name="scara_joint2" type="revolute">
    <parent link="scara_link1"/>
    <child link="scara_link2"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="80" velocity="7"/>
  </joint>
  <link name="scara_link2">
    <inertial>
      <origin xyz="0.15 0 0.08" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0101667" ixy="0" ixz="0" iyy="0.0708333" iyz="0" izz="0.0726667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_link2.stl"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.3 0.1 0.08"/></geometry>
    </collision>
  </link>

  <!-- quill: q3 > 0 moves down -->
  <joint name="scara_joint3" type="prismatic">
    <parent link="scara_link2"/>
    <child link="scara_link3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.2" effort="300" velocity="1.1"/>
  </joint>
  <link name="scara_link3">
    <!-- quill (ball-screw spline shaft) -->
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0134083" ixy="0" ixz="0" iyy="0.0134083" iyz="0" izz="0.00015"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_link3.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.016" length="0.4"/></geometry>
    </collision>
  </link>

  <joint name="scara_joint4" type="revolute">
    <parent link="scara_link3"/>
    <child link="scara_link4"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="10" velocity="25"/>
  </joint>
  <link name="scara_link4">
    <!-- tool-roll flange and tool body -->
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001525" ixy="0" ixz="0" iyy="0.0001525" iyz="0" izz="0.00018"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_link4.stl"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="scara_tool_joint" type="fixed">
    <parent link="scara_link4"/>
    <child link="scara_tool"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="scara_tool">
    <!-- tool tip; tip link -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.66667e-06" ixy="0" ixz="0" iyy="1.66667e-06" iyz="0" izz="2.13333e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/scara/scara_tool.stl"/></geometry>
      <material name="orange"/>
    </visual>
  </link>
</robot>
