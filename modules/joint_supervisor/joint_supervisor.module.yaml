# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_supervisor
summary: >-
  Supervision of a joint-space job: a bad run becomes an error of this task, so that the job fails
  (exit 1) or follows its on_error, instead of ending as a success. It watches the tracking error,
  torques held at their limit, chatter (torque signs flipping cycle after cycle), joints reaching
  their limits, and velocities that are not finite or explode; each failure names the joint and
  the symptom. The checks start `grace` seconds after On, past the switch's transient.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: "The robot's parameters (modules/common/onika_kin.h): each joint's effort limit, when tau_limit is 0."}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: qd, type: double, shape: NDOF, mode: in-var, unit: rad/s}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: tau, type: double, shape: NDOF, mode: in-var, unit: N*m}
modifiers:
  # live: Cycle reads them, so the operator may loosen a bound while the task is on.
  # The defaults (issue 18): joint_ctpd's tour on arm3 and arm6 stays below 2e-3 rad of
  # tracking error, with no torque at its limit and no sign flip above 5% of it
  # (tests/quality), so err_max 0.05 rad and 20% shares leave a wide margin; the window
  # of 50 cycles (0.1 s at 500 Hz, the grace time) judges chatter as soon as the checks start; the
  # arm3 gains of joint_pid on arm6 flip the wrist torques every cycle (chatter, ~100%).
  - {name: err_max, type: double, default: 0.05, min: 0, max: 100, unit: rad, live: true, summary: "Bound on each joint's tracking error |q_ref - q|."}
  - {name: tau_limit, type: double, shape: NDOF, default: 0, min: 0, max: 100000, unit: N*m, live: true, summary: "Each joint's torque limit, the controller's saturation (joint_pid's tau_max); 0 (the default): the joint's URDF effort limit from kin (joint_ctpd's saturation)."}
  - {name: window, type: int32, default: 50, min: 10, max: 4096, summary: "Recent cycles over which saturation and chatter are judged."}
  - {name: sat_share, type: double, default: 0.2, min: 0, max: 1, live: true, summary: "Fails when some torque sits at its limit (within 1%) in more than this share of the window's cycles."}
  - {name: chatter_share, type: double, default: 0.2, min: 0, max: 1, live: true, summary: "Fails when some torque changes sign (each side above 5% of its limit) in more than this share of the window's cycles."}
  - {name: limit_margin, type: double, default: 0.001, min: 0, max: 1, unit: rad, live: true, summary: "Fails when a joint comes this close to a limit (or beyond it)."}
  - {name: qd_max, type: double, default: 50, min: 0, max: 100000, unit: rad/s, live: true, summary: "Fails when a joint velocity is not finite or exceeds this."}
  - {name: grace, type: double, default: 0.1, min: 0, max: 600, unit: s, live: true, summary: "Time after On before the checks start."}
build:
  sources: [joint_supervisor.c]
  libraries: [m]
