# yaml-language-server: $schema=../../../schemas/job.schema.json
# The example job hold as it was before issue 18 (joint_pid with the gains tuned for
# arm3, no supervisor), kept for the plot tests: a run whose gains make it chatter
# still completes, and onika plot warns about it.
# An action requiring a duration object: how long to hold.
kind: job
name: pid_hold
summary: Hold the current joint position for a while.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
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
