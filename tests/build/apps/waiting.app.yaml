# yaml-language-server: $schema=../../../schemas/application.schema.json
# One move under on_error: wait, then home (on_error: fail, the default).
kind: application
name: waiting
summary: A move whose errors wait for the operator, then home.
subsystems:
  - name: arm
    icons:
      - job: wait_move
      - {object: joint_position, value: [0.2, 0.2, 0.2]}
      - job: home
