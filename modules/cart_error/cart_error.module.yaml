# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: cart_error
summary: >-
  Cartesian error of the tool point: its distance to the goal (x_err) and to the reference
  (x_track_err).
timing: periodic
frequency: 500
ports:
  - {var: x_goal, type: double, shape: 3, mode: in-var, unit: m, summary: "The goal point (m)."}
  - {var: x_ref, type: double, shape: 3, mode: in-var, unit: m, summary: "Reference tool point (m)."}
  - {var: x_ee, type: double, shape: 3, mode: in-var, unit: m, summary: "Measured tool point (m)."}
  - {var: x_err, type: double, mode: out-var, unit: m, summary: "|x_goal - x_ee| (m)."}
  - {var: x_track_err, type: double, mode: out-var, unit: m, summary: "|x_ref - x_ee| (m)."}
build:
  sources: [cart_error.c]
  libraries: [m]
