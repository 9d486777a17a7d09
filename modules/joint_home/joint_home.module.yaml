# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_home
summary: >-
  Joint move home: a smooth (quintic) move from the position at the start of the job to the
  robot's start pose q_home (robot_mujoco's q0, or the model's own initial pose), in a given time.
  The same home on every robot, even one whose zero pose is outside its joint limits.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad, summary: The goal is clamped to these limits.}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_home, type: double, shape: NDOF, mode: in-const, unit: rad, summary: "Where to move: the robot interface's start pose."}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Measured position; the move starts from it.}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad, summary: Reference position (rad).}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Reference velocity (rad/s).}
  - {var: traj_done, type: bool, mode: out-var, summary: True once the move's time has elapsed.}
modifiers:
  - {name: duration, type: double, default: 2.0, min: 0.01, max: 600, unit: s, summary: How long the move takes.}
build:
  sources: [joint_home.c]
