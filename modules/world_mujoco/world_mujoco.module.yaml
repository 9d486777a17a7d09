# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: world_mujoco
summary: >-
  One MuJoCo 2.2 world shared by two arms: loads the model, serves each arm its joints (the hinge
  and slide joints whose names start with the arm's prefix), applies both arms' torques and steps
  the simulation once per cycle. Runs in its own service subsystem; see README.md.
timing: periodic
frequency: 500
critical: true   # holds both arms still (locally stable) while a reconfiguration takes more than a cycle
ports:
  - {var: NDOF_left, type: int32, mode: out-const, summary: Number of joints of the left arm.}
  - {var: NDOF_right, type: int32, mode: out-const, summary: Number of joints of the right arm.}
  - {var: q_min_left, type: double, shape: NDOF_left, mode: out-const, summary: Lower joint limits of the left arm (rad or m).}
  - {var: q_max_left, type: double, shape: NDOF_left, mode: out-const, summary: Upper joint limits of the left arm.}
  - {var: q_min_right, type: double, shape: NDOF_right, mode: out-const, summary: Lower joint limits of the right arm.}
  - {var: q_max_right, type: double, shape: NDOF_right, mode: out-const, summary: Upper joint limits of the right arm.}
  - {var: q_left, type: double, shape: NDOF_left, mode: out-both, summary: Measured joint positions of the left arm; the model's initial pose at Init.}
  - {var: qd_left, type: double, shape: NDOF_left, mode: out-var, summary: Measured joint velocities of the left arm.}
  - {var: q_right, type: double, shape: NDOF_right, mode: out-both, summary: Measured joint positions of the right arm; the model's initial pose at Init.}
  - {var: qd_right, type: double, shape: NDOF_right, mode: out-var, summary: Measured joint velocities of the right arm.}
  - {var: tau_left, type: double, shape: NDOF_left, mode: in-var, summary: Joint torques (forces) to apply to the left arm.}
  - {var: tau_right, type: double, shape: NDOF_right, mode: in-var, summary: Joint torques (forces) to apply to the right arm.}
modifiers:
  - {name: model, type: path, summary: The MJCF file of the world (one file with both arms).}
  - {name: left_prefix, type: string, default: left_, summary: The left arm's joints are the hinge and slide joints whose names start with this.}
  - {name: right_prefix, type: string, default: right_, summary: The right arm's joints are the hinge and slide joints whose names start with this.}
  - {name: hold_kp, type: double, default: 200, min: 0, max: 100000, unit: N*m/rad, live: true, summary: Stiffness of the locally stable hold.}
  - {name: hold_kd, type: double, default: 20, min: 0, max: 10000, unit: N*m*s/rad, live: true, summary: Damping of the locally stable hold.}
resources:
  - {name: simulation, summary: "The one MuJoCo model and data of the world: owned and stepped by this task."}
build:
  sources: [world_mujoco.c]
  libraries: [mujoco, m, EGL, z, pthread]   # EGL and zlib: --render's offscreen frames
