# yaml-language-server: $schema=../../schemas/application.schema.json
# The tour on the Franka Emika Panda (examples/robots/panda/): the same jobs
# as tour.app.yaml; only the robot (the subsystem's set: block, with the
# chain cut at the hand and the start pose q0) and the goals, 7 values for
# 7 joints, differ.  home returns to the start pose.
kind: application
name: tour_panda
summary: Visit three joint positions, pausing at each, and return home.
subsystems:
  - name: arm
    set:
      robot.model: ../robots/panda/panda.urdf
      robot.tip: fer_hand
      robot.q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
    icons:
      - job: move_to
      - {object: joint_position, value: [0.6, -0.4, 0.5, -1.8, 0.5, 1.9, 0.3]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [-0.5, 0.3, -0.6, -2.6, -0.4, 1.2, 1.5]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [0.3, 0.8, 0.2, -1.2, 0.3, 2.4, -0.6]}
      - job: home
