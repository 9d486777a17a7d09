# the robot's URDF is broken (a prismatic joint without limit): reported in the URDF, with a note at 'model' here
# expect: E156 at robot.urdf:15:3
kind: job
name: e156_robot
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
