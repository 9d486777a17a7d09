kind: application
name: e120_41
subsystems:
  - name: arm
    icons:
      - app: e120_42
