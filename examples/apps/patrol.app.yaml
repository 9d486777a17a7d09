# yaml-language-server: $schema=../../schemas/application.schema.json
# A complete application made of an incomplete one: each 'visit' icon is an
# action requiring a joint_position, filled by the object after it.
kind: application
name: patrol
summary: Visit two joint positions and return home.
subsystems:
  - name: arm
    icons:
      - app: visit
      - {object: joint_position, value: [0.5, 0.2, 0.5]}
      - app: visit
      - {object: joint_position, value: [-0.5, -0.2, -0.5]}
      - job: home
