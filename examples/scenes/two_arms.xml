<!--
  two_arms.xml - one MuJoCo 2.2 world with two 3-joint arms on one table,
  for the Onika examples of parallel subsystems (module world_mujoco).

  Self-contained MJCF: the arms are written out here (the same kinematics,
  masses and motors as examples/arm/arm3.xml), not included from a robot
  description file.

  The table top is at z = 0.40 m; the left arm stands at x = -0.35 m, the
  right arm at x = +0.35 m, so the arms' reaches (about 0.6 m each) overlap
  above the middle of the table.  The geoms do not collide (contype /
  conaffinity 0): the examples only move in free space, and a collision
  between the arms is not part of the control problem here.

  Joint names are prefixed: left_yaw, left_shoulder, left_elbow and
  right_yaw, right_shoulder, right_elbow.  world_mujoco serves each arm the
  hinge joints whose names start with its prefix, in model order, so
  q_left = [left_yaw, left_shoulder, left_elbow] (rad, zero pose = pointing
  straight up).  Ranges: yaw [-2.6, 2.6], shoulder [-1.7, 1.7], elbow
  [-2.3, 2.3].  Every joint has armature 0.1 kg*m^2 and damping 0.5 N*m*s/rad.
  One torque <motor> per joint (gear 1: ctrl = torque in N*m), control-
  limited: yaw +-20, shoulder +-30, elbow +-15 N*m.

  Timestep 0.002 s: the world task runs at 500 Hz and steps once per cycle.
-->
<mujoco model="two_arms">
  <compiler angle="radian"/>

  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>

  <default>
    <joint type="hinge" limited="true" armature="0.1" damping="0.5"/>
    <geom contype="0" conaffinity="0" rgba="0.85 0.55 0.15 1"/>
    <motor ctrllimited="true" gear="1"/>
    <default class="right">
      <geom rgba="0.25 0.6 0.35 1"/>
    </default>
  </default>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <worldbody>
    <light name="top" pos="0 0 2.5" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.05" rgba="0.8 0.8 0.8 1"/>

    <!-- The table: a top on four legs. -->
    <geom name="table_top" type="box" pos="0 0 0.38" size="0.7 0.4 0.02" rgba="0.55 0.4 0.25 1"/>
    <geom name="leg_1" type="box" pos="-0.65 -0.35 0.18" size="0.03 0.03 0.18" rgba="0.45 0.32 0.2 1"/>
    <geom name="leg_2" type="box" pos="0.65 -0.35 0.18" size="0.03 0.03 0.18" rgba="0.45 0.32 0.2 1"/>
    <geom name="leg_3" type="box" pos="-0.65 0.35 0.18" size="0.03 0.03 0.18" rgba="0.45 0.32 0.2 1"/>
    <geom name="leg_4" type="box" pos="0.65 0.35 0.18" size="0.03 0.03 0.18" rgba="0.45 0.32 0.2 1"/>

    <!-- Left arm. -->
    <geom name="left_pedestal" type="cylinder" pos="-0.35 0 0.45" size="0.09 0.05" rgba="0.3 0.3 0.35 1"/>
    <body name="left_turret" pos="-0.35 0 0.5">
      <joint name="left_yaw" axis="0 0 1" range="-2.6 2.6"/>
      <geom name="left_turret" type="cylinder" pos="0 0 0.04" size="0.07 0.04" mass="1.0" rgba="0.3 0.3 0.35 1"/>
      <body name="left_upper_arm" pos="0 0 0.12">
        <joint name="left_shoulder" axis="0 1 0" range="-1.7 1.7"/>
        <geom name="left_shoulder_hub" type="cylinder" fromto="0 -0.05 0 0 0.05 0" size="0.05" mass="0.01"
              rgba="0.2 0.2 0.2 1"/>
        <geom name="left_upper_arm" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04" mass="1.0"/>
        <body name="left_forearm" pos="0 0 0.3">
          <joint name="left_elbow" axis="0 1 0" range="-2.3 2.3"/>
          <geom name="left_elbow_hub" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.04" mass="0.01"
                rgba="0.2 0.2 0.2 1"/>
          <geom name="left_forearm" type="capsule" fromto="0 0 0 0 0 0.25" size="0.03" mass="0.6"/>
          <body name="left_hand" pos="0 0 0.25">
            <geom name="left_hand" type="sphere" size="0.045" mass="0.2" rgba="0.2 0.4 0.8 1"/>
            <site name="left_tip" pos="0 0 0.045" size="0.01"/>
          </body>
        </body>
      </body>
    </body>

    <!-- Right arm (green). -->
    <geom name="right_pedestal" type="cylinder" pos="0.35 0 0.45" size="0.09 0.05" rgba="0.3 0.3 0.35 1"/>
    <body name="right_turret" pos="0.35 0 0.5" childclass="right">
      <joint name="right_yaw" axis="0 0 1" range="-2.6 2.6"/>
      <geom name="right_turret" type="cylinder" pos="0 0 0.04" size="0.07 0.04" mass="1.0" rgba="0.3 0.3 0.35 1"/>
      <body name="right_upper_arm" pos="0 0 0.12">
        <joint name="right_shoulder" axis="0 1 0" range="-1.7 1.7"/>
        <geom name="right_shoulder_hub" type="cylinder" fromto="0 -0.05 0 0 0.05 0" size="0.05" mass="0.01"
              rgba="0.2 0.2 0.2 1"/>
        <geom name="right_upper_arm" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04" mass="1.0"/>
        <body name="right_forearm" pos="0 0 0.3">
          <joint name="right_elbow" axis="0 1 0" range="-2.3 2.3"/>
          <geom name="right_elbow_hub" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.04" mass="0.01"
                rgba="0.2 0.2 0.2 1"/>
          <geom name="right_forearm" type="capsule" fromto="0 0 0 0 0 0.25" size="0.03" mass="0.6"/>
          <body name="right_hand" pos="0 0 0.25">
            <geom name="right_hand" type="sphere" size="0.045" mass="0.2" rgba="0.8 0.3 0.2 1"/>
            <site name="right_tip" pos="0 0 0.045" size="0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- One torque motor per joint, left arm then right arm. -->
  <actuator>
    <motor name="left_yaw_motor" joint="left_yaw" ctrlrange="-20 20"/>
    <motor name="left_shoulder_motor" joint="left_shoulder" ctrlrange="-30 30"/>
    <motor name="left_elbow_motor" joint="left_elbow" ctrlrange="-15 15"/>
    <motor name="right_yaw_motor" joint="right_yaw" ctrlrange="-20 20"/>
    <motor name="right_shoulder_motor" joint="right_shoulder" ctrlrange="-30 30"/>
    <motor name="right_elbow_motor" joint="right_elbow" ctrlrange="-15 15"/>
  </actuator>
</mujoco>
