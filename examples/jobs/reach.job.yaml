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
#   ct (computed torque, without gravity) -> tau_ct ; grav -> tau_g
#   sum -> tau_cmd ; torque (torque-limit guard) -> tau -> robot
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
  - task: ct
    module: computed_torque
    set: {kp: 400, kd: 40, gravity: false}
    rename: {tau: tau_ct}
  - task: grav
    module: gravity_comp
  - task: sum
    module: torque_sum
    rename: {tau_a: tau_ct, tau_b: tau_g, tau: tau_cmd}
  - task: torque
    module: torque_limit_guard
  - task: err
    module: cart_error
  - task: quality
    module: cart_monitor
    set: {tol: 0.002, window: 0.2}
post:
  until: settled
  timeout: 10
