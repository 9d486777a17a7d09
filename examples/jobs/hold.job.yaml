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
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 4, ki: 2000}   # small kd: a 500 Hz PD loop needs kd * dt / I < 2, and with no rotor inertia (URDF has none) the upright yaw joint has a tiny I
  - task: timer
    module: timer
post:
  until: timer_done
  timeout: 600
