# yaml-language-server: $schema=../../schemas/application.schema.json
# Two arms on one table, each controlled by its own subsystem at its own rate,
# moving through their own goals at the same time. One service subsystem owns
# the world and steps it; the arms meet it through shared state variables
# (modules/world_mujoco/README.md). The arms run the same job; each subsystem
# renames the job's variables into its own part of the table.
kind: application
name: two_arms
summary: Two arms in one world move through their goals in parallel.
subsystems:
  - name: world
    service: true
    icons:
      - job: world
  - name: left
    rename: {NDOF: NDOF_left, q_min: q_min_left, q_max: q_max_left, q: q_left, qd: qd_left, tau: tau_left,
             q_ref: q_ref_left, qd_ref: qd_ref_left, traj_done: done_left, q_err: q_err_left}
    icons:
      - job: arm_move_to
      - {object: joint_position, value: [0.5, -0.4, 0.8]}
      - job: arm_move_to
      - {object: joint_position, value: [-0.5, 0.3, -0.6]}
  - name: right
    rename: {NDOF: NDOF_right, q_min: q_min_right, q_max: q_max_right, q: q_right, qd: qd_right, tau: tau_right,
             q_ref: q_ref_right, qd_ref: qd_ref_right, traj_done: done_right, q_err: q_err_right}
    set: {pid.kp: 300}
    icons:
      - job: arm_move_to
      - {object: joint_position, value: [-0.3, 0.6, -0.2]}
      - job: arm_move_to
      - {object: joint_position, value: [0.4, -0.6, 1.0]}
