# yaml-language-server: $schema=../../../schemas/job.schema.json
# The same move without the fault task (the robot and traj are the same
# tasks as in faulty_move; pid, connected differently, is pid@clean_move).
kind: job
name: clean_move
summary: Move the arm to a joint position.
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
post:
  until: traj_done
  timeout: 10
