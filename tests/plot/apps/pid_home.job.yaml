# yaml-language-server: $schema=../../../schemas/job.schema.json
# The example job home as it was before issue 18 (joint_pid with the gains tuned for
# arm3, no supervisor), kept for the plot tests: a run whose gains make it chatter
# still completes, and onika plot warns about it.
# An action: the goal is set here (0 for every joint), so the job needs no object.
kind: job
name: pid_home
summary: Return every joint to zero, logging the move.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {goal: 0.0, duration: 2.0}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 4, ki: 2000}   # small kd: a 500 Hz PD loop needs kd * dt / I < 2, and with no rotor inertia (URDF has none) the upright yaw joint has a tiny I
  - task: log
    module: logger
    frequency: 50
    set: {file: home_log.csv}
post:
  until: traj_done
  timeout: 10
