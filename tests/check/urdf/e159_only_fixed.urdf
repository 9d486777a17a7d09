<?xml version="1.0"?>
<!-- only a fixed joint -->
<!-- expect: E159 at 4:1 -->
<robot name="t">
  <link name="base"/>
  <joint name="j1" type="fixed">
    <parent link="base"/>
    <child link="l1"/>
  </joint>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
