# yaml-language-server: $schema=../../schemas/job.schema.json
# An action requiring a duration object: how long to hold.
kind: job
name: hold
summary: Hold the current joint position for a while.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../arm/arm3.xml}
  - task: hold
    module: joint_hold
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 40, ki: 2000}
  - task: timer
    module: timer
post:
  until: timer_done
  timeout: 600
