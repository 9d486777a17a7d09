# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: gravity_comp
summary: >-
  Gravity compensation on Simbody: the joint torques that hold the arm against gravity at the
  measured position, from a multibody model built at Init from the robot's kinematic table.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters (modules/common/onika_kin.h).}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: tau_g, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: Gravity torques g(q) (N*m).}
build:
  sources: [gravity_comp.cpp]
  pkg-config: [simbody]
