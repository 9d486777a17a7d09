# yaml-language-server: $schema=../../schemas/module.schema.json
# Why a new module rather than computed_torque with omega/zeta: joint_ctpd is
# a drop-in replacement for joint_pid (the same ports but kin, no qdd_ref:
# joint_traj and joint_hold give none), so the joint-space jobs change one
# task and nothing else; computed_torque stays as it is for its users (reach),
# who give it qdd_ref from the inverse kinematics.
kind: module
name: joint_ctpd
summary: >-
  Robot-independent joint controller: model-based PD (computed torque) on Simbody,
  tau = M(q) a + C(q, qd) qd + g(q) + D (qd + dt a), a = qdd_ref + 2 zeta omega ed + omega^2 e, e = q_ref - q,
  ed = qd_ref - qd, qdd_ref the backward difference of qd_ref, dt D a for a plant with implicit damping
  (MuJoCo Euler; implicit_damping), and each torque saturated at the
  joint's URDF effort limit (from kin). With an exact model every joint's error obeys
  e'' + 2 zeta omega e' + omega^2 e = 0 whatever the robot, so omega and zeta need no tuning per
  robot; keep omega * dt well below 1 (omega <= 100 rad/s at 500 Hz).
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: "The robot's parameters (modules/common/onika_kin.h): the model and the effort limits."}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd_ref, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: tau, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: "Commanded joint torques (N*m), within the effort limits."}
  - {var: q_err, type: double, mode: out-var, unit: rad, summary: Largest absolute joint error (rad).}
modifiers:
  - {name: omega, type: double, default: 30, min: 0, max: 200, unit: rad/s, live: true, summary: "Natural frequency of every joint's error dynamics (Kp = omega^2)."}
  - {name: zeta, type: double, default: 1, min: 0, max: 10, live: true, summary: "Damping ratio of the error dynamics (Kd = 2 zeta omega); 1: critically damped."}
  - {name: feedforward, type: bool, default: true, summary: "Add qdd_ref, the backward difference of qd_ref over the task period, to the commanded acceleration."}
  - {name: implicit_damping, type: bool, default: true, summary: "Add dt D a (D the URDF's joint damping, dt the task period): the plant integrates damping implicitly over one period, as MuJoCo's Euler integrator does with robot_mujoco's one step per Cycle, and its acceleration is (M + dt D)^-1 (tau - h - D qd). False for a plant that is not so integrated."}
  - {name: friction_band, type: double, default: 0.02, min: 0, max: 10, unit: rad/s, live: true, summary: "Compensation of each joint's dry friction f (the URDF's <dynamics friction>, MuJoCo's frictionloss; from kin): f tanh(v / friction_band), v = qd_ref + omega e the velocity the error dynamics ask for, so that the compensation is smooth through v = 0. 0: no compensation."}
  - {name: effort_scale, type: double, default: 1, min: 0.01, max: 1, live: true, summary: "Saturate each torque at this share of the joint's URDF effort (a joint without effort limit: no saturation)."}
build:
  sources: [joint_ctpd.cpp]
  pkg-config: [simbody]
