<?xml version="1.0"?>
<!--
  arm3.urdf - the 3-joint arm of the Onika examples: its one description.

  Every module that needs the robot's numbers gets them from this file:
  MuJoCo 2.2 loads it directly (modules/robot_mujoco), and urdfdom parses
  it into the flat kinematic table `kin` (modules/common/onika_kin.h) from
  which Simbody, forward kinematics and inverse kinematics are built.

  Kinematics (angles in rad, zero pose = arm pointing straight up):
    yaw       revolute about z at the top of the 0.10 m pedestal,
              range [-2.6, 2.6]; no gravity load.
    shoulder  revolute about y, 0.12 m above the yaw joint, [-1.7, 1.7];
              carries the 0.30 m upper arm, the forearm and the hand.
    elbow     revolute about y at the end of the upper arm, [-2.3, 2.3];
              carries the 0.25 m forearm and the hand.
    hand      fixed 0.25 m along the forearm (a 0.2 kg ball).
    tool      fixed 0.045 m beyond the hand centre: the tool point.
  Masses and inertias are those MuJoCo computed from the shapes of the
  former MJCF model (turret cylinder 1.0 kg; upper arm capsule 1.0 kg and
  a 0.01 kg hub; forearm capsule 0.6 kg and a 0.01 kg hub; hand ball
  0.2 kg).  Each joint has viscous damping 0.5 N*m*s/rad.  Effort limits
  (N*m) are those of the former motors: yaw 20, shoulder 30, elbow 15.
  URDF has no rotor (armature) inertia: the wrist-less arm's smallest joint
  inertia is that of the yaw joint when the arm is upright (~0.004 kg*m^2),
  so joint-space gains must respect kd * dt / I < 2 (see the jobs).

  Geometry is visual only (no <collision>): the arm moves in free space.
  The <mujoco> element is MuJoCo's URDF extension (ignored by urdfdom):
  keep the visual geoms, keep fixed-joint links as bodies (so that the
  hand and the tool point exist as bodies, for the cross-checks), take
  inertias from <inertial> only, and use the simulation options of the
  examples (500 Hz, gravity 9.81 m/s^2 along -z, Euler integration, which
  treats joint damping implicitly).
-->
<robot name="arm3">
  <mujoco>
    <compiler discardvisual="false" fusestatic="false" inertiafromgeom="false"/>
    <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>
  </mujoco>

  <material name="orange"><color rgba="0.85 0.55 0.15 1"/></material>
  <material name="dark"><color rgba="0.3 0.3 0.35 1"/></material>
  <material name="blue"><color rgba="0.2 0.4 0.8 1"/></material>

  <!-- Fixed pedestal (welded to the world). -->
  <link name="base">
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.09" length="0.1"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="turret"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="20" velocity="3"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="turret">
    <inertial>
      <origin xyz="0 0 0.04"/>
      <mass value="1.0"/>
      <inertia ixx="0.00175833333333" iyy="0.00175833333333" izz="0.00245" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.04"/>
      <geometry><cylinder radius="0.07" length="0.08"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="shoulder" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.7" upper="1.7" effort="30" velocity="3"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 0.148514851485"/>
      <mass value="1.01"/>
      <inertia ixx="0.0111169782521" iyy="0.0111148949187" izz="0.000790432389937" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.04" length="0.3"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="2.3" effort="15" velocity="3"/>
    <dynamics damping="0.5"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.122950819672"/>
      <mass value="0.61"/>
      <inertia ixx="0.00452902185792" iyy="0.00452768852459" izz="0.000271885057471" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.125"/>
      <geometry><cylinder radius="0.03" length="0.25"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <joint name="wrist" type="fixed">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
  </joint>

  <link name="hand">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.000162" iyy="0.000162" izz="0.000162" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <joint name="tip" type="fixed">
    <parent link="hand"/>
    <child link="tool"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>

  <!-- The tool point: the end of the chain, massless. -->
  <link name="tool"/>
</robot>
