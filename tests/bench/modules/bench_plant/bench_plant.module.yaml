# yaml-language-server: $schema=../../../../schemas/module.schema.json
# Benchmark-only module (tests/bench): a cheap plant with the robot
# interface's first six ports, so that the executive's own cost is not hidden
# behind a physics step.
kind: module
name: bench_plant
summary: A cheap stand-in for robot_mujoco (NDOF double integrators), for the benchmarks.
timing: periodic
frequency: 500
critical: true
ports:
  - {var: NDOF, type: int32, mode: out-const}
  - {var: q_min, type: double, shape: NDOF, mode: out-const, unit: rad}
  - {var: q_max, type: double, shape: NDOF, mode: out-const, unit: rad}
  - {var: q, type: double, shape: NDOF, mode: out-both, unit: rad}
  - {var: qd, type: double, shape: NDOF, mode: out-var, unit: rad/s}
  - {var: tau, type: double, shape: NDOF, mode: in-var, unit: N*m}
modifiers:
  - {name: ndof, type: int32, default: 3, min: 1, max: 32, summary: Number of joints.}
build:
  sources: [bench_plant.c]
