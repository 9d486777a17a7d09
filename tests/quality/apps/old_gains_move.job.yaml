# yaml-language-server: $schema=../../../schemas/job.schema.json
# The joint move as it was before issue 18: joint_pid with the gains tuned
# for arm3 (kp 400, kd 4, ki 2000, tau_max 50), now under joint_supervisor
# at its defaults. On arm6 the wrist chatters: the job must fail.
kind: job
name: old_gains_move
summary: A joint move with joint_pid's arm3 gains, supervised.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {duration: 1.5}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 4, ki: 2000}
  - task: watch
    module: joint_supervisor
post:
  until: traj_done
  timeout: 10
