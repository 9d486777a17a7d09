kind: job
name: pc_or
summary: ends when either holds (the timer, first)
tasks:
  - {task: robot, module: robot_mujoco, set: {model: ../../../examples/robots/arm3.urdf}}
  - {task: traj, module: joint_traj, set: {goal: 0.1, duration: 1.0}}
  - {task: pid, module: joint_pid, set: {kp: 400, kd: 4, ki: 2000}}
  - {task: timer, module: timer, set: {duration: 0.3}}
post: {until: "traj_done or timer_done", timeout: 5}
