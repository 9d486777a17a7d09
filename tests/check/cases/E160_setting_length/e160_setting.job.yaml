# the job sets a goal of 2 values for the 3-joint example arm (examples/robots/arm3.urdf)
# expect: E160 at 12:13
kind: job
name: e160_setting
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set:
      goal: [0.0, 0.5]
  - task: pid
    module: joint_pid
post:
  until: traj_done
  timeout: 10
