# a modifier list holds the non-finite number .inf
# expect: E005 at 13:21
kind: job
name: e005_inf_in_list
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: arm3.xml}
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
    set: {kp: [400, .inf, 400]}
post: {until: q_err < 0.01, timeout: 5}
