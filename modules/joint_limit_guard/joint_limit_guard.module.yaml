# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_limit_guard
summary: >-
  Joint-limit guard: keeps a joint reference at least a margin inside the joint limits (and its
  velocity pointing inwards there), raising limit_active while it has to. The margin is per joint
  type: `margin` (rad) for a revolute joint, `margin_prismatic` (m) for a prismatic one, the types
  from the robot's kinematic table (a model without one, an MJCF, gets `margin` for every joint).
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: NKIN, type: int32, mode: in-const}
  - {var: kin, type: double, shape: NKIN, capacity: 1024, mode: in-const, summary: "The robot's parameters (modules/common/onika_kin.h): the joints' types."}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_cmd, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Reference to guard (rad).}
  - {var: qd_cmd, type: double, shape: NDOF, mode: in-var, unit: rad/s, summary: Its velocity (rad/s).}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad, summary: Guarded reference.}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Guarded velocity.}
  - {var: limit_active, type: bool, mode: out-var, summary: True in a cycle where some joint was held at its guarded limit.}
modifiers:
  - {name: margin, type: double, default: 0.02, min: 0, max: 1, unit: rad, summary: Distance kept from each limit of a revolute joint.}
  - {name: margin_prismatic, type: double, default: 0.002, min: 0, max: 1, unit: m, summary: Distance kept from each limit of a prismatic joint.}
build:
  sources: [joint_limit_guard.c]
