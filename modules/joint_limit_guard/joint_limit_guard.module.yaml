# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: joint_limit_guard
summary: >-
  Joint-limit guard: keeps a joint reference at least `margin` inside the joint limits (and its
  velocity pointing inwards there), raising limit_active while it has to.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q_min, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_max, type: double, shape: NDOF, mode: in-const, unit: rad}
  - {var: q_cmd, type: double, shape: NDOF, mode: in-var, unit: rad, summary: Reference to guard (rad).}
  - {var: qd_cmd, type: double, shape: NDOF, mode: in-var, unit: rad/s, summary: Its velocity (rad/s).}
  - {var: q_ref, type: double, shape: NDOF, mode: out-var, unit: rad, summary: Guarded reference.}
  - {var: qd_ref, type: double, shape: NDOF, mode: out-var, unit: rad/s, summary: Guarded velocity.}
  - {var: limit_active, type: bool, mode: out-var, summary: True in a cycle where some joint was held at its guarded limit.}
modifiers:
  - {name: margin, type: double, default: 0.02, min: 0, max: 1, unit: rad, summary: Distance kept from each limit.}
build:
  sources: [joint_limit_guard.c]
