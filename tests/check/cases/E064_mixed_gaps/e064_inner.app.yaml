kind: application
name: e064_inner
subsystems:
  - name: arm
    icons:
      - job: move_to
      - job: hold
