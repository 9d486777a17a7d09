# yaml-language-server: $schema=../../schemas/job.schema.json
# An action requiring an object: the goal of joint_traj is filled by the
# joint_position object that follows this job in an application.
kind: job
name: move_to
summary: Move the arm smoothly to a joint position.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm3.urdf}
  - task: traj
    module: joint_traj
    set: {duration: 1.5}
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
  - task: watch
    module: joint_supervisor    # a bad run fails the job, naming the joint and the symptom
post:
  until: traj_done and q_err < 0.001   # the move's time is up and the arm is there (joint_ctpd's q_err, rad)
  timeout: 10
