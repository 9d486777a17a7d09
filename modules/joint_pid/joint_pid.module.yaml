# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_pid
summary: Joint-space PID controller with torque saturation; with ki = 0 (the default) it is a PD controller.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd_ref, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: tau, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: Commanded joint torques (N*m).}
  - {var: q_err, type: double, mode: out-var, unit: rad, summary: Largest absolute joint error (rad).}
modifiers:
  # live: Cycle reads them, so the operator may tune them while the task is on
  - {name: kp, type: double, shape: NDOF, default: 100, min: 0, max: 100000, unit: N*m/rad, live: true}
  - {name: kd, type: double, shape: NDOF, default: 10, min: 0, max: 10000, unit: N*m*s/rad, live: true}
  - {name: ki, type: double, shape: NDOF, default: 0, min: 0, max: 100000, unit: N*m/(rad*s), live: true, summary: "Integral gain; a change is bumpless (the integral term sums ki e dt)."}
  - {name: tau_max, type: double, shape: NDOF, default: 50, min: 0, max: 10000, unit: N*m, live: true, summary: Saturation of each torque.}
build:
  sources: [joint_pid.c]
  libraries: [m]
