<robot name="l">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <limit effort="10" velocity="2"/></joint>
</robot>
