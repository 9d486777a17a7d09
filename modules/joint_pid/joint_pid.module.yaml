# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_pid
summary: >-
  Joint-space PID controller with torque saturation; with ki = 0 (the default) it is a PD controller.
  Its gains are torques, so they depend on each joint's inertia I (kg*m^2, the diagonal of M(q)
  that the robot interface's kin gives, with the link inertias of the joints beyond): stable only
  while kd dt / I < 2 (the discrete PD at period dt) and ki < kp kd / I (Routh, continuous PID).
  For gains that do not depend on the robot use joint_ctpd (the example jobs do).
# Stability limits, for joint j of effective inertia I_j (M(q)_jj, which varies with q; the
# smallest over the workspace is what counts), period dt (500 Hz: 0.002 s), kp, kd, ki per joint:
#  - discrete PD: the velocity term alone, tau = -kd qd over one period, changes qd by
#    -kd dt / I_j qd; beyond a factor 2 it overshoots and grows: kd dt / I_j < 2, i.e.
#    kd < 2 I_j / dt = 1000 I_j at 500 Hz.  arm6's wrist joints (I of order 1e-4 kg*m^2) need kd
#    below a few tenths, so kd 4 (tuned for arm3) makes their torques flip between the limits
#    every cycle (tests/quality: forearm_roll at once, the supervisor fails the job at t=0.1 s).
#    A 7-joint arm's joint 7 with I = 0.001 kg*m^2: kd < 1.
#  - with the position term (semi-implicit Euler, as MuJoCo's): kp dt^2 / I_j < 4 - 2 kd dt / I_j.
#  - continuous PID on I s^2 + kd s + kp + ki / s: Routh-Hurwitz gives ki < kp kd / I_j
#    (kp 400, kd 4, ki 2000 needs I_j < 0.8 kg*m^2); with kd < 2 I_j / dt, ki < 2 kp / dt is
#    necessary too.
#  - saturation (tau_max, and robot_mujoco clamps at the URDF effort) breaks every linear bound:
#    a joint whose effort is below tau_max saturates before joint_pid knows it.
# joint_supervisor (in the example jobs) turns a violation into a failed job: chatter.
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
