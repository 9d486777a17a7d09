# yaml-language-server: $schema=../../schemas/job.schema.json
# An action requiring a cartesian_pose [x, y, z, roll, pitch, yaw] (m, rad;
# roll-pitch-yaw as in URDF, R = Rz(yaw) Ry(pitch) Rx(roll), of the tool
# frame: the chain's last link, robot.tip): move the tool frame there, the
# point on a straight line and the orientation about one fixed axis
# (slerp), with model-based control built from the robot's URDF; it ends
# once the tool has settled within 0.5 mm and 0.25 degree of the goal.
# Shared by every robot of at least 6 joints: an application chooses the
# robot in its subsystem's set: (see reach_pose_arm6.app.yaml and
# reach_pose_panda.app.yaml).  arm3 (3 joints) cannot take a pose goal:
# with fewer than 6 joints the tool's point and orientation cannot be
# chosen independently, and the ik task (pose_ik) refuses such a robot at
# start-up; use the reach job and a cartesian_point.
#
#   robot -> q, qd, kin ; fk -> x_ee, R_ee ; traj -> x_ref, xd_ref, R_ref, w_ref, x_goal, R_goal
#   ik (6-D damped least squares) -> q_ik, qd_ik, qdd_ref
#   limits (joint-limit guard) -> q_ref, qd_ref
#   ctl (joint_ctpd: model-based PD with gravity and friction, the same
#        settings on every robot) -> tau_cmd ; torque (torque-limit guard) -> tau -> robot
#   err -> x_err, x_track_err ; rot_err -> r_err, r_track_err
#   quality -> settled, and the printed figures ; watch: a bad run fails the job
kind: job
name: reach_pose
summary: Move the tool frame to a pose (position and orientation) and settle there.
tasks:
  - task: robot
    module: robot_mujoco
    set: {model: ../robots/arm6.urdf}
  - task: fk
    module: fk
  - task: traj
    module: pose_traj
    set: {duration: 2.0}
  - task: ik
    module: pose_ik
    rename: {q_ref: q_ik, qd_ref: qd_ik}
  - task: limits
    module: joint_limit_guard
    rename: {q_cmd: q_ik, qd_cmd: qd_ik}
  - task: ctl
    module: joint_ctpd          # model-based PD: the same settings on every robot
    rename: {tau: tau_cmd}
  - task: torque
    module: torque_limit_guard
  - task: err
    module: cart_error
  - task: rot_err
    module: pose_error
  - task: quality
    module: pose_monitor
    set: {tol: 0.0005, rot_tol: 0.00436, window: 0.2}
  - task: watch
    module: joint_supervisor   # chatter, saturation, a large tracking error: the job fails
post:
  until: settled
  timeout: 10
