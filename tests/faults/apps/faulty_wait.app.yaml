# yaml-language-server: $schema=../../../schemas/application.schema.json
# faulty, with the faulty move waiting for the operator (on_error: wait):
# the fault suspends its task, the arm holds, and the move goes on after
# `onika ctl SOCKET clear fault`.
kind: application
name: faulty_wait
summary: Three moves of one arm; the second one goes through a fault-injection task and waits for the operator on a fault.
subsystems:
  - name: arm
    icons:
      - job: clean_move
      - {object: joint_position, value: [0.5, -0.3, 0.6]}
      - job: faulty_move_wait
      - {object: joint_position, value: [-0.4, 0.3, -0.5]}
      - job: clean_move
      - {object: joint_position, value: [0.0, 0.0, 0.0]}
