# yaml-language-server: $schema=../../schemas/job.schema.json
# An action: the goal is the robot's start pose (robot_mujoco's q_home: its q0,
# by default the URDF's zero), so the job needs no object, and home is a pose
# within the limits on every robot (the Panda's zero pose is not).
kind: job
name: home
summary: Return to the start pose, logging the move.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm3.urdf}
  - task: home
    module: joint_home
    set: {duration: 2.0}
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
  - task: watch
    module: joint_supervisor    # a bad run fails the job, naming the joint and the symptom
  - task: log
    module: logger
    frequency: 50
    set: {file: home_log.csv}
post:
  until: traj_done and q_err < 0.001   # the move's time is up and the arm is there (joint_ctpd's q_err, rad)
  timeout: 10
