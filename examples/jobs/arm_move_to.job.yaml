# yaml-language-server: $schema=../../schemas/job.schema.json
# An arm's move, without a robot interface of its own: the arm's joints come
# from another subsystem (the shared world), so they are 'external'. Used by
# both arms of examples/apps/two_arms.app.yaml, each renaming the variables.
kind: job
name: arm_move_to
summary: Move one arm of a shared world to a joint position.
external: [NDOF, q_min, q_max, q, qd]
tasks:
  - task: traj
    module: joint_traj
    set: {duration: 1.5}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 20, ki: 400}
post:
  until: traj_done
  timeout: 10
