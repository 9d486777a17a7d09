# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: cart_traj
summary: >-
  Cartesian trajectory generator: a smooth (quintic) straight-line move of the tool point from where
  it is when the job starts to a goal point, in a given time.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const, summary: "Number of driven joints (from the robot interface)."}
  - {var: NKIN, type: int32, mode: in-const, summary: "Elements of kin."}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters; the start point is computed from q with them.}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Measured position; the move starts from its tool point.}
  - {var: x_ref, type: double, shape: 3, mode: out-var, unit: m, summary: Reference tool point (m).}
  - {var: xd_ref, type: double, shape: 3, mode: out-var, unit: m/s, summary: Reference tool velocity (m/s).}
  - {var: x_goal, type: double, shape: 3, mode: out-var, unit: m, summary: The goal of the running move (m).}
  - {var: cart_done, type: bool, mode: out-var, summary: True once the move's time has elapsed.}
modifiers:
  - {name: goal, object: cartesian_point, summary: Where to move the tool point.}
  - {name: duration, type: double, default: 2.0, min: 0.01, max: 600, unit: s, summary: How long the move takes.}
build:
  sources: [cart_traj.cpp]
