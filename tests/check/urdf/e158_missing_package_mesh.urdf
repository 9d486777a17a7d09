<?xml version="1.0"?>
<!-- a package:// mesh that is not there -->
<!-- expect: E158 at 14:42 -->
<robot name="t">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><mesh filename="package://t_description/meshes/nowhere.stl"/></geometry></collision>
  </link>
</robot>
