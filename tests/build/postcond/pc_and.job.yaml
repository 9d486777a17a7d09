kind: job
name: pc_and
summary: ends when both hold (the move, last)
tasks:
  - {task: robot, module: robot_mujoco, set: {model: ../../../examples/robots/arm3.urdf}}
  - {task: traj, module: joint_traj, set: {goal: 0.2, duration: 0.6}}
  - {task: pid, module: joint_pid, set: {kp: 400, kd: 4, ki: 2000}}
  - {task: timer, module: timer, set: {duration: 0.2}}
post:
  until: >-
    traj_done and
    timer_done
  timeout: 5
