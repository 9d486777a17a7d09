<?xml version="1.0"?>
<!--
  fixed_inner.urdf - a chain with a fixed link inside it:
  revolute (j1) - revolute (j2) - fixed (spacer) - revolute (j3).

  No <mujoco> element: MuJoCo 2.2's URDF import fuses static bodies
  (fusestatic, its default for URDF), so the link 'block', fixed to 'l2'
  with an offset and a rotation, is merged into l2's body (its mass, centre
  of mass and inertia combined with l2's), and j3's body hangs from l2's.
  Onika's conversion (modules/common/onika_kin_urdf.cpp) merges it too, in
  j2's frame, and composes the spacer's pose into j3's origin.
  The block's inertia has products, and the spacer turns j3's axis off the
  parent's axes, so that nothing is aligned by chance.
-->
<robot name="fixed_inner">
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
      <origin xyz="0 0 0.05"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" iyy="0.002" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.7" effort="30" velocity="3"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" iyy="0.004" izz="0.0008" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="spacer" type="fixed">
    <parent link="l2"/>
    <child link="block"/>
    <origin xyz="0.05 0 0.2" rpy="0.3 0 0.2"/>
  </joint>
  <link name="block">
    <inertial>
      <origin xyz="0.02 0.01 0.03" rpy="0.1 0.2 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.0015" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>

  <joint name="j3" type="revolute">
    <parent link="block"/>
    <child link="l3"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0" upper="2.0" effort="10" velocity="3"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
</robot>
