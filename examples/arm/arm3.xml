<!--
  arm3.xml - a 3-joint arm for the Onika examples (MuJoCo 2.2 MJCF).

  Kinematics (all angles in rad, zero pose = arm pointing straight up):
    yaw       hinge about the vertical z axis at the top of the base,
              range [-2.6, 2.6]; no gravity load.
    shoulder  hinge about y, 0.12 m above the yaw joint, range [-1.7, 1.7];
              carries the 0.30 m upper arm, the forearm and the hand
              against gravity (about 3 N*m at 0.8 rad).
    elbow     hinge about y at the end of the upper arm, range [-2.3, 2.3];
              carries the 0.25 m forearm and the hand.
  Masses: turret 1.0 kg, upper arm 1.0 kg, forearm 0.6 kg, hand 0.2 kg.
  Every joint has armature 0.1 kg*m^2 (the reflected inertia of a geared
  motor) and viscous damping 0.5 N*m*s/rad.  The armature keeps the
  smallest joint inertia near 0.1 kg*m^2, so that a 500 Hz discrete PD loop
  with kd up to ~80 N*m*s/rad stays well inside its stability limit
  (kd * dt / inertia < 2).
  Actuators: one torque <motor> per joint (gear 1, so ctrl = torque in N*m),
  control-limited: yaw +-20, shoulder +-30, elbow +-15 N*m.
  Timestep 0.002 s: the robot task runs at 500 Hz and steps once per cycle.
  The arm's geoms do not collide (contype/conaffinity 0): the examples only
  move in free space.
-->
<mujoco model="arm3">
  <compiler angle="radian"/>

  <!-- Euler integration (MuJoCo's default) treats joint damping implicitly. -->
  <option timestep="0.002" gravity="0 0 -9.81" integrator="Euler"/>

  <default>
    <joint type="hinge" limited="true" armature="0.1" damping="0.5"/>
    <geom contype="0" conaffinity="0" rgba="0.85 0.55 0.15 1"/>
    <motor ctrllimited="true" gear="1"/>
  </default>

  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6"/>
  </visual>

  <worldbody>
    <light name="top" pos="0 0 2" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" rgba="0.8 0.8 0.8 1"/>

    <!-- Fixed pedestal. -->
    <geom name="pedestal" type="cylinder" pos="0 0 0.05" size="0.09 0.05" rgba="0.3 0.3 0.35 1"/>

    <!-- Turret: turns about z on top of the pedestal. -->
    <body name="turret" pos="0 0 0.1">
      <joint name="yaw" axis="0 0 1" range="-2.6 2.6"/>
      <geom name="turret" type="cylinder" pos="0 0 0.04" size="0.07 0.04" mass="1.0" rgba="0.3 0.3 0.35 1"/>

      <!-- Upper arm: 0.30 m, hinged at the shoulder. -->
      <body name="upper_arm" pos="0 0 0.12">
        <joint name="shoulder" axis="0 1 0" range="-1.7 1.7"/>
        <geom name="shoulder_hub" type="cylinder" fromto="0 -0.05 0 0 0.05 0" size="0.05" mass="0.01"
              rgba="0.2 0.2 0.2 1"/>
        <geom name="upper_arm" type="capsule" fromto="0 0 0 0 0 0.3" size="0.04" mass="1.0"/>

        <!-- Forearm: 0.25 m, hinged at the elbow. -->
        <body name="forearm" pos="0 0 0.3">
          <joint name="elbow" axis="0 1 0" range="-2.3 2.3"/>
          <geom name="elbow_hub" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.04" mass="0.01"
                rgba="0.2 0.2 0.2 1"/>
          <geom name="forearm" type="capsule" fromto="0 0 0 0 0 0.25" size="0.03" mass="0.6"/>

          <!-- Hand: a ball with a tool-tip site. -->
          <body name="hand" pos="0 0 0.25">
            <geom name="hand" type="sphere" size="0.045" mass="0.2" rgba="0.2 0.4 0.8 1"/>
            <site name="tip" pos="0 0 0.045" size="0.01"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- One torque motor per joint; actuator order = joint order = q[0..2]. -->
  <actuator>
    <motor name="yaw_motor" joint="yaw" ctrlrange="-20 20"/>
    <motor name="shoulder_motor" joint="shoulder" ctrlrange="-30 30"/>
    <motor name="elbow_motor" joint="elbow" ctrlrange="-15 15"/>
  </actuator>
</mujoco>
