kind: application
name: e120_60
subsystems:
  - name: arm
    icons:
      - app: e120_61
