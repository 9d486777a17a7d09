# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: fk
summary: >-
  Forward kinematics: the tool point's position x_ee and its 3 x NDOF position Jacobian J at the
  measured joint position, from the robot's kinematic table.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters (modules/common/onika_kin.h).}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: NJAC, type: int32, mode: out-const, summary: Elements of J (3 NDOF).}
  - {var: x_ee, type: double, shape: 3, mode: out-var, unit: m, summary: Tool point in the world frame (m).}
  - {var: J, type: double, shape: NJAC, capacity: 120, mode: out-var, unit: m/rad, summary: "Position Jacobian, row-major: J[r * NDOF + j] = d x_ee[r] / d q[j] (m/rad)."}
build:
  sources: [fk.cpp]
