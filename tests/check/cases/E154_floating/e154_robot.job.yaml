# the robot's URDF is broken (a floating base): reported in the URDF, with a note at 'model' here
# expect: E154 at robot.urdf:6:26
kind: job
name: e154_robot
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
