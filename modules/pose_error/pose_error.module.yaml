# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: pose_error
summary: >-
  Orientation error of the tool frame: the angle of the rotation between the goal and the measured
  frame (r_err) and between the reference and the measured frame (r_track_err). With cart_error
  (the position errors) it gives a pose's errors.
timing: periodic
frequency: 500
ports:
  - {var: R_goal, type: double, shape: 9, mode: in-var, unit: "1", summary: "Goal orientation, a rotation matrix, row-major (unitless)."}
  - {var: R_ref, type: double, shape: 9, mode: in-var, unit: "1", summary: "Reference orientation, a rotation matrix, row-major (unitless)."}
  - {var: R_ee, type: double, shape: 9, mode: in-var, unit: "1", summary: "Measured orientation of the tool frame (fk), a rotation matrix, row-major (unitless)."}
  - {var: r_err, type: double, mode: out-var, unit: rad, summary: "Angle of R_goal R_ee^T, in [0, pi] (rad)."}
  - {var: r_track_err, type: double, mode: out-var, unit: rad, summary: "Angle of R_ref R_ee^T, in [0, pi] (rad)."}
build:
  sources: [pose_error.cpp]
