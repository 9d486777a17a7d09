# yaml-language-server: $schema=../../../schemas/job.schema.json
# The example job move_to as it was before issue 18 (joint_pid with the gains tuned for
# arm3, no supervisor), kept for the plot tests: a run whose gains make it chatter
# still completes, and onika plot warns about it.
# An action requiring an object: the goal of joint_traj is filled by the
# joint_position object that follows this job in an application.
kind: job
name: pid_move_to
summary: Move the arm smoothly to a joint position.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../../../examples/robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {duration: 1.5}
  - task: pid
    module: joint_pid
    set: {kp: 400, kd: 4, ki: 2000}   # small kd: a 500 Hz PD loop needs kd * dt / I < 2, and with no rotor inertia (URDF has none) the upright yaw joint has a tiny I
post:
  until: traj_done
  timeout: 10
