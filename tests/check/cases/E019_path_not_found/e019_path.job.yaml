# the robot's model file does not exist
# expect: E019 at 7:18
kind: job
name: e019_path
tasks:
  - task: robot
    set: {model: no_such_arm.xml}
    module: robot_mujoco
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
