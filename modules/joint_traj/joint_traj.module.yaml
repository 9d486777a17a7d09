# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_traj
summary: >-
  Joint trajectory generator: a smooth (quintic) move from the position at the start of the job
  to a goal, clamped to the joint limits, in a given time.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad, summary: The goal is clamped to these limits.}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Measured position; the move starts from it.}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad, summary: Reference position (rad).}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Reference velocity (rad/s).}
  - {var: traj_done, type: bool, mode: out-var, summary: True once the move's time has elapsed.}
modifiers:
  - {name: goal, object: joint_position, summary: Where to move.}
  - {name: duration, type: double, default: 2.0, min: 0.01, max: 600, unit: s, summary: How long the move takes.}
build:
  sources: [joint_traj.c]
  libraries: [m]
