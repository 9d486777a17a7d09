<?xml version="1.0"?>
<!--
  arm6.urdf - a small 6R arm (PUMA-like: waist, shoulder, elbow and a
  roll-pitch-roll wrist) that moves in 3-D.  Its one description: MuJoCo
  2.2 loads this file directly, urdfdom parses it into `kin`
  (modules/common/onika_kin.h).

  Zero pose (angles in rad): the upper arm points straight up, the forearm
  and the wrist point forward horizontally (the elbow joint's origin is
  pitched by pi/2), so the zero pose is away from the elbow and shoulder
  singularities, a good start for Cartesian moves.
    mount         fixed: a 0.05 m riser on the pedestal, turned 0.3 rad
                  about z (a fixed joint with a rotation, folded into
                  the waist joint's origin by urdfdom's users)
    waist         z, 0.10 m above the riser            [-2.8, 2.8]
    shoulder      y, 0.10 m up, 0.08 m to the side      [-1.9, 1.9]
    elbow         y, 0.35 m up the upper arm, -0.06 m back to the arm's
                  plane, pitched pi/2 (forearm forward) [-2.4, 2.4]
    forearm_roll  along the forearm, 0.24 m             [-2.8, 2.8]
    wrist_pitch   y, 0.06 m further                     [-2.0, 2.0]
    wrist_roll    along the wrist, 0.06 m further       [-3.0, 3.0]
    flange        fixed 0.03 m further: a 0.15 kg gripper, merged into the
                  wrist_roll body
    tip           fixed 0.06 m beyond the flange: the tool point.
  Masses (kg): turret 2.0, upper arm 2.5, forearm 1.5, wrist links 0.6,
  0.4, 0.2, gripper 0.15.  Some inertias have products of inertia and one
  inertial frame is rotated, so the conversion of full inertia tensors is
  exercised by the cross-checks (tests/models).  Viscous damping and effort
  limits per joint are below.

  Geometry is visual only (no <collision>).  The <mujoco> element is
  MuJoCo's URDF extension (ignored by urdfdom), as in arm3.urdf.
-->
<robot name="arm6">
  <mujoco>
    <compiler discardvisual="false" fusestatic="false" inertiafromgeom="false"/>
    <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  </mujoco>

  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="dark"><color rgba="0.3 0.3 0.35 1"/></material>
  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>

  <link name="base">
    <visual>
      <origin xyz="0 0 0.025"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="mount" type="fixed">
    <parent link="base"/>
    <child link="riser"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.3"/>
  </joint>

  <link name="riser">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" iyy="0.002" izz="0.003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="waist" type="revolute">
    <parent link="riser"/>
    <child link="turret"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="40" velocity="3"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="turret">
    <inertial>
      <origin xyz="0 0.02 0.05"/>
      <mass value="2.0"/>
      <inertia ixx="0.006" iyy="0.0055" izz="0.004" ixy="0" ixz="0" iyz="0.0003"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.07" length="0.1"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0.08 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="60" velocity="3"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.005 0 0.175"/>
      <mass value="2.5"/>
      <inertia ixx="0.028" iyy="0.0285" izz="0.003" ixy="0.0004" ixz="-0.0006" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.175"/>
      <geometry><box size="0.07 0.07 0.35"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 -0.06 0.35" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.4" upper="2.4" effort="30" velocity="3"/>
    <dynamics damping="0.4"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0 0.005 0.12" rpy="0.1 0 0.2"/>
      <mass value="1.5"/>
      <inertia ixx="0.010" iyy="0.0098" izz="0.0015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.12"/>
      <geometry><cylinder radius="0.035" length="0.24"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="forearm_roll" type="revolute">
    <parent link="forearm"/>
    <child link="wrist1"/>
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="10" velocity="4"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="wrist1">
    <inertial>
      <origin xyz="0 0 0.03"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" iyy="0.0008" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="wrist_pitch" type="revolute">
    <parent link="wrist1"/>
    <child link="wrist2"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="8" velocity="4"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="wrist2">
    <inertial>
      <origin xyz="0 0 0.03"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="0.05 0.05 0.06"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="wrist_roll" type="revolute">
    <parent link="wrist2"/>
    <child link="wrist3"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="5" velocity="5"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="wrist3">
    <inertial>
      <origin xyz="0 0 0.015"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.00012" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015"/>
      <geometry><cylinder radius="0.025" length="0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="flange" type="fixed">
    <parent link="wrist3"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.03" rpy="0 0 0.5"/>
  </joint>

  <link name="gripper">
    <inertial>
      <origin xyz="0.01 0 0.02"/>
      <mass value="0.15"/>
      <inertia ixx="0.00006" iyy="0.00005" izz="0.00004" ixy="0" ixz="0.00001" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02"/>
      <geometry><box size="0.06 0.02 0.04"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <joint name="tip" type="fixed">
    <parent link="gripper"/>
    <child link="tool"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>

  <!-- The tool point: the end of the chain, massless. -->
  <link name="tool"/>
</robot>
