# yaml-language-server: $schema=../../../schemas/application.schema.json
# The first move of tour_arm6 with the old gains (old_gains_move.job.yaml).
kind: application
name: old_gains_arm6
summary: One joint move of arm6 with joint_pid's arm3 gains; the supervisor fails it.
subsystems:
  - name: arm
    set: {robot.model: ../../../examples/robots/arm6.urdf}
    icons:
      - job: old_gains_move
      - {object: joint_position, value: [0.6, -0.4, 0.9, 0.5, -0.6, 0.8]}
