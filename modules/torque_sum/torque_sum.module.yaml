# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: torque_sum
summary: >-
  Torque summer: tau = tau_a + tau_b, so that several torque sources (renamed to tau_a, tau_b)
  respect the single-writer rule; chain summers for more sources.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: tau_a, type: double, shape: NDOF, mode: in-var, unit: N*m}
  - {var: tau_b, type: double, shape: NDOF, mode: in-var, unit: N*m}
  - {var: tau, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: The sum (N*m).}
build:
  sources: [torque_sum.c]
