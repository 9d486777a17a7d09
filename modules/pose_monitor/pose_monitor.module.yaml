# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: pose_monitor
summary: >-
  Control quality of a pose move: raises `settled` once the move is done and the tool frame has
  stayed within `tol` of the goal point and within `rot_tol` of the goal orientation for `window`
  seconds, and prints the move's settle time, final errors and RMS tracking errors (position and
  orientation) when the job ends.
timing: periodic
frequency: 500
ports:
  - {var: x_goal, type: double, shape: 3, mode: in-var, unit: m, summary: The goal point (m).}
  - {var: R_goal, type: double, shape: 9, mode: in-var, unit: "1", summary: "The goal orientation, a rotation matrix, row-major (unitless)."}
  - {var: x_err, type: double, mode: in-var, unit: m, summary: Distance to the goal point (m).}
  - {var: x_track_err, type: double, mode: in-var, unit: m, summary: Distance to the reference point (m).}
  - {var: r_err, type: double, mode: in-var, unit: rad, summary: Rotation angle to the goal orientation (rad).}
  - {var: r_track_err, type: double, mode: in-var, unit: rad, summary: Rotation angle to the reference orientation (rad).}
  - {var: cart_done, type: bool, mode: in-var, summary: The move's time has elapsed.}
  - {var: settled, type: bool, mode: out-var, summary: "Done, and within tol of the goal point and rot_tol of its orientation for window seconds."}
modifiers:
  - {name: tol, type: double, default: 0.001, min: 0, max: 1, unit: m, summary: Settling band around the goal point.}
  - {name: rot_tol, type: double, default: 0.0087, min: 0, max: 3.2, unit: rad, summary: "Settling band around the goal orientation (0.0087 rad: 0.5 degree)."}
  - {name: window, type: double, default: 0.2, min: 0, max: 60, unit: s, summary: How long both errors must stay in their bands.}
build:
  sources: [pose_monitor.cpp]
