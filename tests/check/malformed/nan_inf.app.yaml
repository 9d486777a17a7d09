kind: application
name: nan_inf
subsystems:
  - name: s
    icons:
      - job: move_to
      - {object: joint_position, value: [.nan, .inf, -.inf]}
