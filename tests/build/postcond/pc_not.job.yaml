kind: job
name: pc_not
summary: ends while the move is not done, once the timer is
tasks:
  - {task: robot, module: robot_mujoco, set: {model: ../../../examples/robots/arm3.urdf}}
  - {task: traj, module: joint_traj, set: {goal: 0.3, duration: 5.0}}
  - {task: pid, module: joint_pid, set: {kp: 400, kd: 4, ki: 2000}}
  - {task: timer, module: timer, set: {duration: 0.25}}   # not pc_and's timer, which carries on, done
post: {until: "not (traj_done or q_err > 10) and timer_done == true", timeout: 5}
