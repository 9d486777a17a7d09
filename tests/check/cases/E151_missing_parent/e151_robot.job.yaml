# the robot's URDF is broken (joint j1 names parent link bsae (a typo)): reported in the URDF, with a note at 'model' here
# expect: E151 at robot.urdf:7:19
kind: job
name: e151_robot
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: robot.urdf}
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
