kind: application
name: e120_48
subsystems:
  - name: arm
    icons:
      - app: e120_49
