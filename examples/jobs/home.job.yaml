# yaml-language-server: $schema=../../schemas/job.schema.json
# An action: the goal is set here (0 for every joint), so the job needs no object.
kind: job
name: home
summary: Return every joint to zero, logging the move.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../arm/arm3.xml}
  - task: traj
    module: joint_traj
    set: {goal: 0.0, duration: 2.0}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 40, ki: 2000}
  - task: log
    module: logger
    frequency: 50
    set: {file: home_log.csv}
post:
  until: traj_done
  timeout: 10
