# yaml-language-server: $schema=../../schemas/application.schema.json
# The tour on the 6R arm: the same jobs as tour.app.yaml, only the robot
# (the subsystem's set: line) and the goals, 6 values for 6 joints, differ.
kind: application
name: tour_arm6
summary: Visit three joint positions, pausing at each, and return home.
subsystems:
  - name: arm
    set: {robot.model: ../robots/arm6.urdf}     # tour.app.yaml says arm3.urdf
    icons:
      - job: move_to
      - {object: joint_position, value: [0.6, -0.4, 0.9, 0.5, -0.6, 0.8]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [-0.5, 0.3, -0.6, -0.4, 0.5, -0.7]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [0.3, 0.8, 0.2, 0.3, 0.4, 0.6]}
      - job: home
