# yaml-language-server: $schema=../../../schemas/job.schema.json
# move_to, but a suspended task waits for the operator's clear (on_error: wait).
kind: job
name: wait_move
summary: Move the arm to a joint position; an error waits for the operator.
on_error: wait
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
  - task: pid
    module: joint_pid
post:
  until: traj_done
  timeout: 10
