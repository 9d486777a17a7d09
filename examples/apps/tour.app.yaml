# yaml-language-server: $schema=../../schemas/application.schema.json
# A complete application: three goals, a pause at each, then home.
kind: application
name: tour
summary: Visit three joint positions, pausing at each, and return home.
subsystems:
  - name: arm
    set: {robot.model: ../robots/arm3.urdf}     # tour_arm6.app.yaml says arm6.urdf
    icons:
      - job: move_to
      - {object: joint_position, value: [0.6, -0.4, 0.9]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [-0.5, 0.3, -0.6]}
      - job: hold
      - {object: duration, value: 0.5}
      - job: move_to
      - {object: joint_position, value: [0.3, 0.8, 0.2]}
      - job: home
