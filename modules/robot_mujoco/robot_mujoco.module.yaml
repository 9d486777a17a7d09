# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: robot_mujoco
summary: >-
  Robot interface to a MuJoCo 2.2 model (URDF or MJCF): loads the model, gives its joint count,
  limits and (from a URDF, parsed by urdfdom) its kinematic and dynamic parameters, applies the
  joint torques and steps the simulation once per cycle.
timing: periodic
frequency: 500
critical: true   # holds the arm still (locally stable) while a reconfiguration takes more than a cycle
ports:
  - {var: NDOF, type: int32, mode: out-const, from_model: joint_count, summary: "Number of actuated joints (a URDF's moving joints: known at check time)."}
  - {var: q_min, type: double, shape: NDOF, mode: out-const, unit: rad, summary: Lower joint limits (rad).}
  - {var: q_max, type: double, shape: NDOF, mode: out-const, unit: rad, summary: Upper joint limits (rad).}
  - {var: q, type: double, shape: NDOF, mode: out-both, unit: rad, summary: Measured joint positions (rad); the model's initial pose at Init.}
  - {var: qd, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Measured joint velocities (rad/s).}
  - {var: tau, type: double, shape: NDOF, mode: in-var, unit: N*m, summary: Joint torques to apply (N*m).}
  - {var: q_home, type: double, shape: NDOF, mode: out-const, unit: rad, summary: "The start pose (rad, or m for a prismatic joint): q0, or the model's own initial pose; where a home job returns (joint_home)."}
  - {var: NKIN, type: int32, mode: out-const, summary: Length of kin.}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: out-const, summary: "The robot's kinematic and dynamic parameters, from its URDF (layout: modules/common/onika_kin.h); no joints for an MJCF model."}
modifiers:
  - {name: model, type: path, format: urdf, summary: "The robot's URDF file (or an MJCF file with one motor per joint), read by onika check too."}
  - {name: tip, type: string, default: "", summary: "A URDF's chain ends at this link (its flange, hand or tool frame): the driven joints are the moving joints from the root to it, root to tip; the rest of the tree hangs rigidly from the chain, its moving joints (a hand's fingers) held at their zero (clamped into their range) by this task, not part of NDOF. Empty: the URDF's only chain (a tree whose moving joints are on one path from the root; fixed branches allowed). Read by onika check too."}
  - {name: q0, type: double, shape: NDOF, default: 0, from_model: start_pose, min: -1000, max: 1000, unit: rad, summary: "The joint positions at Init (rad, or m for a prismatic joint), each within its limits. All zero (the default): the model's own initial pose (a URDF's zero)."}
  - {name: hold_kp, type: double, default: 200, min: 0, max: 100000, unit: N*m/rad, live: true, summary: Stiffness of the locally stable hold.}
  - {name: hold_kd, type: double, default: 20, min: 0, max: 10000, unit: N*m*s/rad, live: true, summary: Damping of the locally stable hold.}
resources:
  - {name: simulation, summary: The MuJoCo model and data that the task owns and steps.}
build:
  sources: [robot_mujoco.c, ../common/onika_kin_urdf.cpp]
  libraries: [mujoco, m, EGL, z, pthread]   # EGL and zlib: --render's offscreen frames
  pkg-config: [urdfdom]
