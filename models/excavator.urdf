<?xml version="1.0"?>
<!--
  Manipulator of a ~20 t crawler excavator (proportions of the Liebherr R 920 / R 922 class with a
  5.7 m monoblock boom, 2.9 m stick and a ~1 m3 bucket), HapticTwin model. Not a vendor model:
  lengths are typical published dimensions for this class, rounded; the boom is modelled by its
  straight chord (pivot to stick pivot), the visual mesh shows the bent "banana" shape.

  Frames: excavator_base is the ground point below the swing axis (x forward, z up), i.e. the
  undercarriage. excavator_upper is the slewing upper carriage (frame on the swing axis, 1.0 m above
  ground). Boom, stick and bucket frames have x along the link chord at q = 0.

  Kinematics:
    excavator_swing   base  -> upper  at (0, 0, 1.0)    CONTINUOUS about +z (unlimited slewing)
    excavator_boom    upper -> boom   at (0.2, 0, 1.0)  revolute about -y (boom foot 2.0 m above
                                                        ground, 0.2 m forward of the swing axis;
                                                        q > 0 RAISES the boom)
    excavator_stick   boom  -> stick  at (5.7, 0, 0)    revolute about +y (q > 0 folds the stick in,
                                                        tip towards the machine)
    excavator_bucket  stick -> bucket at (2.9, 0, 0)    revolute about +y (q > 0 curls the bucket)
    excavator_bucket_tip_joint (fixed) bucket -> excavator_bucket_tip at (1.5, 0, 0) (cutting edge)
  All three boom-plane axes are parallel (horizontal, along the upper carriage's y axis).

  Joint limits:
    joint              type        lower   upper   unit  effort [N m]  velocity [rad/s]
    excavator_swing    continuous  -       -       rad    65000        0.9   (~8.6 rpm)
    excavator_boom     revolute    -0.85   1.0     rad   400000        0.5   (boom chord angle above horizontal)
    excavator_stick    revolute     0.6    2.7     rad   250000        0.7   (fold relative to the boom chord)
    excavator_bucket   revolute    -0.6    2.2     rad   150000        1.2   (curl relative to the stick)

  q = 0: boom chord horizontal, stick and bucket straight out along it: tip at (10.3, 0, 2.0), the
  kinematic zero (the stick range starts at 0.6 rad, so q = 0 is outside the stick limits).
  A pose inside all limits, e.g. as a start pose: q = (0, 0.4, 1.6, 1.2), tip at (5.40, 0, 0.50).
  Working envelope with these limits (FK over the ranges): max reach at ground level ~9.96 m,
  max tip height ~9.2 m, max dig depth ~6.7 m below ground, in line with this machine class
  (the boom range of the straight-chord model was chosen to reproduce such an envelope).
  Recommended static scale for a UR16e-sized haptic robot: 0.1 (10 m reach -> ~1 m).

  Base link: excavator_base. Tip link (single leaf): excavator_bucket_tip. Units: m, rad, kg.
  Inertials: rough masses for the class (HapticTwin ignores them). Meshes from tools/make_meshes.py.
-->
<robot name="excavator">
  <material name="yellow"><color rgba="0.95 0.75 0.1 1"/></material>
  <material name="dark"><color rgba="0.2 0.2 0.2 1"/></material>

  <link name="excavator_base">
    <!-- undercarriage / ground reference below the swing axis -->
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="8000"/>
      <inertia ixx="5173.33" ixy="0" ixz="0" iyy="13573.3" iyz="0" izz="17413.3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_base.stl"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <geometry><box size="4.4 2.6 0.9"/></geometry>
    </collision>
  </link>

  <!-- slewing ring: unlimited rotation -->
  <joint name="excavator_swing" type="continuous">
    <parent link="excavator_base"/>
    <child link="excavator_upper"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="65000" velocity="0.9"/>
  </joint>
  <link name="excavator_upper">
    <!-- upper carriage (house, cab, counterweight) -->
    <inertial>
      <origin xyz="-1.2 0 0.7" rpy="0 0 0"/>
      <mass value="9500"/>
      <inertia ixx="6974.58" ixy="0" ixz="0" iyy="15991.7" iyz="0" izz="18912.9"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_upper.stl"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="-0.95 0 0.675" rpy="0 0 0"/>
      <geometry><box size="3.9 2.5 1.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.5 0.8 1.65" rpy="0 0 0"/>
      <geometry><box size="1.6 0.9 0.7"/></geometry>
    </collision>
  </link>

  <!-- boom foot 2.0 m above ground; q > 0 raises the boom -->
  <joint name="excavator_boom" type="revolute">
    <parent link="excavator_upper"/>
    <child link="excavator_boom_link"/>
    <origin xyz="0.2 0 1" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.85" upper="1" effort="400000" velocity="0.5"/>
  </joint>
  <link name="excavator_boom_link">
    <inertial>
      <origin xyz="2.7 0 0.35" rpy="0 0 0"/>
      <mass value="1800"/>
      <inertia ixx="147" ixy="0" ixz="0" iyy="4947" iyz="0" izz="4947"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_boom_link.stl"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="1.45 0 0.375" rpy="0 -0.25307565216460226 0"/>
      <geometry><box size="2.995 0.7 0.6"/></geometry>
    </collision>
    <collision>
      <origin xyz="4.3 0 0.375" rpy="0 0.26171350240120506 0"/>
      <geometry><box size="2.899 0.6 0.5"/></geometry>
    </collision>
  </link>

  <!-- boom length 5.7 m; q > 0 folds the stick in -->
  <joint name="excavator_stick" type="revolute">
    <parent link="excavator_boom_link"/>
    <child link="excavator_stick_link"/>
    <origin xyz="5.7 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.6" upper="2.7" effort="250000" velocity="0.7"/>
  </joint>
  <link name="excavator_stick_link">
    <inertial>
      <origin xyz="1.2 0 0" rpy="0 0 0"/>
      <mass value="900"/>
      <inertia ixx="37.875" ixy="0" ixz="0" iyy="915.375" iyz="0" izz="907.875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_stick_link.stl"/></geometry>
      <material name="yellow"/>
    </visual>
    <collision>
      <origin xyz="1.175 0 0" rpy="0 0 0"/>
      <geometry><box size="3.45 0.45 0.55"/></geometry>
    </collision>
  </link>

  <!-- stick length 2.9 m; q > 0 curls the bucket -->
  <joint name="excavator_bucket" type="revolute">
    <parent link="excavator_stick_link"/>
    <child link="excavator_bucket_link"/>
    <origin xyz="2.9 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="2.2" effort="150000" velocity="1.2"/>
  </joint>
  <link name="excavator_bucket_link">
    <inertial>
      <origin xyz="0.8 0 0.25" rpy="0 0 0"/>
      <mass value="850"/>
      <inertia ixx="141.844" ixy="0" ixz="0" iyy="199.219" iyz="0" izz="261.375"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_bucket_link.stl"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.75 0 0.185" rpy="0 0 0"/>
      <geometry><box size="1.5 1.2 0.77"/></geometry>
    </collision>
  </link>

  <!-- bucket pivot to cutting edge 1.5 m -->
  <joint name="excavator_bucket_tip_joint" type="fixed">
    <parent link="excavator_bucket_link"/>
    <child link="excavator_bucket_tip"/>
    <origin xyz="1.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="excavator_bucket_tip">
    <!-- bucket cutting edge (teeth); tip link -->
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="50"/>
      <inertia ixx="5.05667" ixy="0" ixz="0" iyy="0.135417" iyz="0" izz="5.16208"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>  <!-- mesh is authored in this link's frame -->
      <geometry><mesh filename="../meshes/excavator/excavator_bucket_tip.stl"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
</robot>
