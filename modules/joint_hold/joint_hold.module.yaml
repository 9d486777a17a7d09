# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_hold
summary: Holds the joint position that the arm has when the job starts (a constant reference, zero velocity).
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s}
build:
  sources: [joint_hold.c]
