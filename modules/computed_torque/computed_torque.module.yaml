# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: computed_torque
summary: >-
  Computed torque (inverse dynamics) on Simbody: tau = M(q) (qdd_ref + kp e + kd ed) + C(q, qd) qd
  + g(q) + D qd, with e = q_ref - q and ed = qd_ref - qd, from a multibody model built at Init from
  the robot's kinematic table (D: the URDF's joint damping).
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters (modules/common/onika_kin.h).}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd_ref, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: qdd_ref, type: double, shape: NDOF, mode: in-var, unit: rad/s^2, summary: "Reference acceleration (rad/s^2): the feed-forward."}
  - {var: tau, type: double, shape: NDOF, mode: out-var, unit: N*m, summary: Commanded joint torques (N*m).}
  - {var: q_err, type: double, mode: out-var, unit: rad, summary: Largest absolute joint error (rad).}
modifiers:
  - {name: kp, type: double, default: 400, min: 0, max: 1000000, unit: 1/s^2, live: true, summary: Position gain of the linearized error dynamics (natural frequency squared).}
  - {name: kd, type: double, default: 40, min: 0, max: 10000, unit: 1/s, live: true, summary: Velocity gain (2 zeta omega).}
  - {name: gravity, type: bool, default: true, summary: "Include g(q); false when a gravity_comp task supplies it (summed by torque_sum)."}
build:
  sources: [computed_torque.cpp]
  pkg-config: [simbody]
