# the robot's URDF is broken (an element is not closed): reported in the URDF, with a note at 'model' here
# expect: E150 at robot.urdf:13:9
kind: job
name: e150_robot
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
