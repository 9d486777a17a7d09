# yaml-language-server: $schema=../../schemas/job.schema.json
# An action: the goal is set here (0 for every joint), so the job needs no object.
kind: job
name: home
summary: Return every joint to zero, logging the move.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {goal: 0.0, duration: 2.0}
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
  - task: watch
    module: joint_supervisor    # a bad run fails the job, naming the joint and the symptom
  - task: log
    module: logger
    frequency: 50
    set: {file: home_log.csv}
post:
  until: traj_done
  timeout: 10
