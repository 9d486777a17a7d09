# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: pose_traj
summary: >-
  Pose trajectory generator: moves the tool frame from its pose when the job starts to a goal pose
  in a given time, the point on a straight line and the orientation along the geodesic (slerp,
  about one fixed axis), both with cart_traj's smooth (quintic) time law.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const, summary: "Number of driven joints (from the robot interface)."}
  - {var: NKIN, type: int32, mode: in-const, summary: "Elements of kin."}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: The robot's parameters; the start pose is computed from q with them.}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Measured position; the move starts from its tool frame.}
  - {var: x_ref, type: double, shape: 3, mode: out-var, unit: m, summary: Reference tool point (m).}
  - {var: xd_ref, type: double, shape: 3, mode: out-var, unit: m/s, summary: Reference tool velocity (m/s).}
  - {var: x_goal, type: double, shape: 3, mode: out-var, unit: m, summary: The goal point of the running move (m).}
  - {var: R_ref, type: double, shape: 9, mode: out-var, unit: "1", summary: "Reference orientation of the tool frame, a rotation matrix, row-major (unitless)."}
  - {var: w_ref, type: double, shape: 3, mode: out-var, unit: rad/s, summary: "Reference angular velocity of the tool frame, world frame (rad/s)."}
  - {var: R_goal, type: double, shape: 9, mode: out-var, unit: "1", summary: "The goal orientation of the running move, a rotation matrix, row-major (unitless)."}
  - {var: cart_done, type: bool, mode: out-var, summary: True once the move's time has elapsed.}
modifiers:
  - {name: goal, object: cartesian_pose, summary: "Where to move the tool frame: [x, y, z, roll, pitch, yaw] (m, rad; URDF's fixed-axis rpy)."}
  - {name: duration, type: double, default: 2.0, min: 0.01, max: 600, unit: s, summary: How long the move takes.}
build:
  sources: [pose_traj.cpp]
