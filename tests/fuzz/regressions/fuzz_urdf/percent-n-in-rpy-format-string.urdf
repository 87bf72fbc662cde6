<robot name="r">
 <link name="a"><inertial><oriin gxyz="0 0 0.1" rpy="0 0 0"/><mahild link="b"/><orss value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  <visual><geometry><mesh filename="meshes/r_foot.stl" scale="1 1 1"/></geometry><material name="m"><color rgba="1 0 0 1"/></material></visual></link>
 <link name="b"/>
 <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 1" rpy="0 0 1.57</jo%nt>"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/></joint>
</robot>
