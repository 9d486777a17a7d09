# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: cart_monitor
summary: >-
  Control quality of a Cartesian move: raises `settled` once the move is done and the tool point has
  stayed within `tol` of the goal for `window` seconds, and prints the move's settle time, final
  error and RMS tracking error when the job ends.
timing: periodic
frequency: 500
ports:
  - {var: x_goal, type: double, shape: 3, mode: in-var, unit: m, summary: "The goal point; a change starts a new move (m)."}
  - {var: x_err, type: double, mode: in-var, unit: m, summary: Distance to the goal (m).}
  - {var: x_track_err, type: double, mode: in-var, unit: m, summary: Distance to the reference (m).}
  - {var: cart_done, type: bool, mode: in-var, summary: The move's time has elapsed.}
  - {var: settled, type: bool, mode: out-var, summary: "Done, and within tol of the goal for window seconds."}
modifiers:
  - {name: tol, type: double, default: 0.002, min: 0, max: 1, unit: m, summary: Settling band around the goal.}
  - {name: window, type: double, default: 0.2, min: 0, max: 60, unit: s, summary: How long the error must stay in the band.}
build:
  sources: [cart_monitor.c]
  libraries: [m]
