<!--chain|base|tool|1.5-->
<robot name="mixed">
  <link name="world"/>
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="tool"/>
  <joint name="fix0" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.3"/></joint>
  <joint name="rev" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="2"/></joint>
  <joint name="pri" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0" rpy="1.5707963 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.4" effort="100" velocity="0.5"/></joint>
  <joint name="con" type="continuous"><parent link="l2"/><child link="l3"/>
    <axis xyz="0 1 1"/></joint>
  <joint name="fix1" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.05"/></joint>
</robot>
