# the start pose q0 puts arm3's elbow (limits [-2.3, 2.3]) at 2.5 rad; the program would refuse it at start-up
# expect: E162 at 9:15
kind: job
name: e162_start_pose
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../../examples/robots/arm3.urdf,
          q0: [0.0, 0.5, 2.5]}
  - task: hold
    module: joint_hold
  - task: ctl
    module: joint_ctpd
post:
  until: never
  timeout: 10
