# yaml-language-server: $schema=../../../schemas/application.schema.json
# One arm: a clean move, a move through the fault task, a clean move home.
kind: application
name: faulty
summary: Three moves of one arm; the second one goes through a fault-injection task.
subsystems:
  - name: arm
    icons:
      - job: clean_move
      - {object: joint_position, value: [0.5, -0.3, 0.6]}
      - job: faulty_move
      - {object: joint_position, value: [-0.4, 0.3, -0.5]}
      - job: clean_move
      - {object: joint_position, value: [0.0, 0.0, 0.0]}
