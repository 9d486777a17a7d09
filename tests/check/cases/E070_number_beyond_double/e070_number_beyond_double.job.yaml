# the post-condition compares with 1e999, beyond the range of a double
# expect: E070 at 13:19
kind: job
name: e070_number_beyond_double
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../../examples/robots/arm3.urdf}
  - {task: traj, module: joint_traj, set: {goal: 0.0, duration: 1.0}}
  - {task: pid, module: joint_pid}
post:
  timeout: 5
  until: "q_err < 1e999"
