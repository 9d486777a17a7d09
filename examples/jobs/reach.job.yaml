# yaml-language-server: $schema=../../schemas/job.schema.json
# An action requiring a cartesian_point: move the tool point there in a
# straight line, with model-based control built from the robot's URDF.
# Shared by every robot: an application chooses the robot with
#   subsystems: [{name: arm, set: {robot.model: ROBOT.urdf}, ...}]
# (see reach_arm3.app.yaml and reach_arm6.app.yaml), and nothing here
# depends on the number of joints.  For a pose goal (position and
# orientation, a cartesian_pose) see reach_pose.job.yaml.
#
#   robot -> q, qd, kin ; fk -> x_ee ; traj -> x_ref, xd_ref, x_goal
#   ik (damped least squares) -> q_ik, qd_ik, qdd_ref
#   limits (joint-limit guard) -> q_ref, qd_ref
#   ctl (joint_ctpd: model-based PD with gravity and friction, the same
#        settings on every robot) -> tau_cmd ; torque (torque-limit guard) -> tau -> robot
#   watch (joint_supervisor) fails the job on a bad run
#   err -> x_err, x_track_err ; quality -> settled, and the printed figures
kind: job
name: reach
summary: Move the tool point to a Cartesian point and settle there.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm3.urdf}
  - task: fk
    module: fk
  - task: traj
    module: cart_traj
    set: {duration: 1.5}
  - task: ik
    module: dls_ik
    rename: {q_ref: q_ik, qd_ref: qd_ik}
  - task: limits
    module: joint_limit_guard
    rename: {q_cmd: q_ik, qd_cmd: qd_ik}
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
    rename: {tau: tau_cmd}
  - task: torque
    module: torque_limit_guard
  - task: watch
    module: joint_supervisor    # a bad run fails the job, naming the joint and the symptom
  - task: err
    module: cart_error
  - task: quality
    module: cart_monitor
    set: {tol: 0.0005, window: 0.2}   # settled: within 0.5 mm of the goal for 0.2 s
post:
  until: settled
  timeout: 10
