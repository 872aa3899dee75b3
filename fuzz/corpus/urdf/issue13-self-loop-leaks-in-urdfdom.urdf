<robot name=><link name="panda_link3">
</link><joint name=""type="revolute"><parent link="panda_link3"/> <child link="panda_link3"/><limit effort="8"velocity="5"/></joint></robot>