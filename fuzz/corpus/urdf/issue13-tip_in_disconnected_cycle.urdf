<!--chain|a|y-->
<robot name="d">
  <link name="a"/><link name="b"/><link name="x"/><link name="y"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jx" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="jy" type="fixed"><parent link="y"/><child link="x"/></joint>
</robot>
