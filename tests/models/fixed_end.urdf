<?xml version="1.0"?>
<!--
  fixed_end.urdf - a chain that ends on fixed joints:
  revolute (j1) - revolute (j2) - prismatic (j3) - fixed (mount) - flange
  - fixed (tcp) - tool.

  No <mujoco> element: MuJoCo 2.2's URDF import fuses static bodies
  (fusestatic, its default for URDF), so 'flange' (a 0.2 kg disc, offset
  and turned) and 'tool' (massless) are merged into l3's body: MuJoCo has
  no body for either. Without a tip, the chain's end (Onika's tool frame)
  is 'tool', 45 mm beyond the flange and off its axis; with the tip
  'flange', it is the flange.
-->
<robot name="fixed_end">
  <link name="base"/>

  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.08"/>
      <mass value="1.2"/>
      <inertia ixx="0.003" iyy="0.003" izz="0.002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.15"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.7" effort="30" velocity="3"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0 0 0.15"/>
      <mass value="0.9"/>
      <inertia ixx="0.007" iyy="0.007" izz="0.0009" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="j3" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="50" velocity="0.5"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.4"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0002" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="mount" type="fixed">
    <parent link="l3"/>
    <child link="flange"/>
    <origin xyz="0.01 0 0.1" rpy="0 0.4 0.3"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0.01"/>
      <mass value="0.2"/>
      <inertia ixx="0.00006" iyy="0.00006" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="tcp" type="fixed">
    <parent link="flange"/>
    <child link="tool"/>
    <origin xyz="0.03 0 0.045"/>
  </joint>
  <link name="tool"/>
</robot>
