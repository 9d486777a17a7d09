# the robot's URDF is broken (link tool is attached by no joint: a second root): reported in the URDF, with a note at 'model' here
# expect: E152 at robot.urdf:15:3
kind: job
name: e152_robot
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
