# Level 3 (innermost), incomplete: move_to has no object (one gap of type joint_position).
kind: application
name: nest_inner
subsystems:
  - name: arm
    icons:
      - job: move_to
      - job: hold
      - {object: duration, value: 0.2}
