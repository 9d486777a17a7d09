# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: pose_ik
summary: >-
  Damped least-squares inverse kinematics of the tool frame (position and orientation) on Eigen:
  turns a pose reference into joint references, integrating qd = J^T (J J^T + damping^2 I6)^-1 v,
  J the 6 x NDOF Jacobian (position rows, then angular rows) and v = (xd_ref + gain (x_ref - x),
  w_ref + gain rot_log(R_ref R^T)). Refuses at Init a robot of fewer than 6 joints; a joint
  at its guarded limit is fixed and the others do the work, as in dls_ik.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const, summary: "Number of driven joints (from the robot interface)."}
  - {var: NKIN, type: int32, mode: in-const, summary: "Elements of kin."}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters (modules/common/onika_kin.h).}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad, summary: "Lower joint limits (rad, or m for a prismatic joint)."}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad, summary: "Upper joint limits (rad, or m for a prismatic joint)."}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Measured position; the joint references start from it.}
  - {var: x_ref, type: double, shape: 3, mode: in-var, unit: m, summary: Reference tool point (m).}
  - {var: xd_ref, type: double, shape: 3, mode: in-var, unit: m/s, summary: Reference tool velocity (m/s).}
  - {var: R_ref, type: double, shape: 9, mode: in-var, unit: "1", summary: "Reference orientation of the tool frame, a rotation matrix, row-major (unitless)."}
  - {var: w_ref, type: double, shape: 3, mode: in-var, unit: rad/s, summary: "Reference angular velocity of the tool frame, world frame (rad/s)."}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad, summary: Joint reference (rad).}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Joint reference velocity (rad/s).}
  - {var: qdd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s^2, summary: "Joint reference acceleration (rad/s^2): the difference of successive qd_ref."}
modifiers:
  - {name: damping, type: double, default: 0.02, min: 0, max: 10, unit: m or rad, live: true, summary: "DLS damping, on the position (m) and the angular (rad) rows alike: bounds the joint speeds near singularities."}
  - {name: gain, type: double, default: 20, min: 0, max: 1000, unit: 1/s, live: true, summary: "Feedback of the pose error of the joint reference (closed-loop IK), for the position and the orientation error alike."}
  - {name: margin, type: double, default: 0.02, min: 0, max: 1, unit: rad, live: true, summary: "Distance kept from a revolute joint's limits (joint_limit_guard's margin): a joint there is fixed and the others do the work."}
  - {name: margin_prismatic, type: double, default: 0.002, min: 0, max: 1, unit: m, live: true, summary: "Distance kept from a prismatic joint's limits (joint_limit_guard's margin_prismatic)."}
build:
  sources: [pose_ik.cpp]
  pkg-config: [eigen3]
