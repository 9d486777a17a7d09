# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: torque_limit_guard
summary: >-
  Torque-limit guard: saturates each commanded torque to a fraction of the joint's effort limit
  from the robot's URDF (kin), and fails on a non-finite command.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters; the effort limits are used.}
  - {var: tau_cmd, type: double, shape: NDOF, mode: in-var, unit: N*m, summary: Torques to guard (N*m).}
  - {var: tau, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: Guarded torques (N*m).}
  - {var: tau_saturated, type: bool, mode: out-var, summary: True in a cycle where some torque was saturated.}
modifiers:
  - {name: scale, type: double, default: 1.0, min: 0, max: 1, summary: Fraction of each effort limit allowed.}
build:
  sources: [torque_limit_guard.c]
