# yaml-language-server: $schema=../../schemas/application.schema.json
# Move the tool frame to three poses in turn, [x, y, z, roll, pitch, yaw]
# (m, rad; URDF's roll-pitch-yaw), each turning the tool by 40 to 90
# degrees, with the shared job reach_pose.  reach_pose_arm6.app.yaml and
# reach_pose_panda.app.yaml differ only in the robot chosen in the
# subsystem's set: (and the application's name): the model, the tip (the
# tool frame: arm6's tool link, the Panda's fer_hand_tcp between its
# fingers) and the start pose q0 (arm6's zero pose has its wrist stretched,
# wrist_pitch 0, a wrist singularity; the Panda's zero pose is outside joint
# 4's limits, so it starts in its "ready" pose).  The goals are inside both
# robots' reach, with every joint away from its limits.
kind: application
name: reach_pose_panda
summary: Move the tool frame to three poses in turn.
subsystems:
  - name: arm
    set:
      robot.model: ../robots/panda/panda.urdf
      robot.tip: fer_hand_tcp
      robot.q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
    icons:
      - job: reach_pose
      - {object: cartesian_pose, value: [0.4, 0.0, 0.4, 3.1416, 0, 1.5708]}
      - job: reach_pose
      - {object: cartesian_pose, value: [0.45, -0.15, 0.3, 2.7, 0.3, 1.0]}
      - job: reach_pose
      - {object: cartesian_pose, value: [0.3, 0.2, 0.45, 2.8, -0.3, 2.2]}
