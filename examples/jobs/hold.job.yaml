# yaml-language-server: $schema=../../schemas/job.schema.json
# An action requiring a duration object: how long to hold.
kind: job
name: hold
summary: Hold the current joint position for a while.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm3.urdf}
  - task: hold
    module: joint_hold
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
  - task: watch
    module: joint_supervisor    # a bad run fails the job, naming the joint and the symptom
  - task: timer
    module: timer
post:
  until: timer_done
  timeout: 600
