# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: fk
summary: >-
  Forward kinematics: the tool frame's position x_ee and orientation R_ee, its 3 x NDOF position
  Jacobian J and its 3 x NDOF angular Jacobian J_w at the measured joint position, from the robot's
  kinematic table.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const, summary: "Number of driven joints (from the robot interface)."}
  - {var: NKIN, type: int32, mode: in-const, summary: "Elements of kin."}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters (modules/common/onika_kin.h).}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: "Measured joint position (rad)."}
  - {var: NJAC, type: int32, mode: out-const, summary: Elements of J (3 NDOF).}
  - {var: x_ee, type: double, shape: 3, mode: out-var, unit: m, summary: Tool point in the world frame (m).}
  - {var: J, type: double, shape: NJAC, capacity: 120, mode: out-var, unit: m/rad, summary: "Position Jacobian, row-major: J[r * NDOF + j] = d x_ee[r] / d q[j] (m/rad)."}
  - {var: R_ee, type: double, shape: 9, mode: out-var, unit: "1", summary: "Orientation of the tool frame in the world frame, a rotation matrix, row-major: column c is the tool's axis c in world coordinates (unitless)."}
  - {var: J_w, type: double, shape: NJAC, capacity: 120, mode: out-var, unit: rad/rad, summary: "Angular Jacobian, row-major: the tool's angular velocity in the world frame is J_w qd; J_w[r * NDOF + j] is joint j's axis (revolute) or 0 (prismatic) (rad/s per rad/s)."}
build:
  sources: [fk.cpp]
