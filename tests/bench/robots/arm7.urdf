<?xml version="1.0"?>
<!--
  arm7.urdf - a 7-DOF arm for the benchmarks (tests/bench): examples/robots/arm6.urdf
  with one more joint, wrist_pitch2 (about y, between wrist_roll and the
  flange, on a small link wrist4).  Everything else is arm6's.
-->
<robot name="arm7">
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

  <joint name="wrist_pitch2" type="revolute">
    <parent link="wrist3"/>
    <child link="wrist4"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="4" velocity="5"/>
    <dynamics damping="0.05"/>
  </joint>

  <link name="wrist4">
    <inertial>
      <origin xyz="0 0 0.01"/>
      <mass value="0.1"/>
      <inertia ixx="0.00005" iyy="0.00005" izz="0.00004" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>

  <joint name="flange" type="fixed">
    <parent link="wrist4"/>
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
