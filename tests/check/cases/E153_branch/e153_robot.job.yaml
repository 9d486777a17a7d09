# the robot's URDF is broken (link l1 has two child joints: a branch): reported in the URDF, with a note at 'model' here
# expect: E153 at robot.urdf:24:3
kind: job
name: e153_robot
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
