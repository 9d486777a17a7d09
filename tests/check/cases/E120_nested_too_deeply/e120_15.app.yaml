kind: application
name: e120_15
subsystems:
  - name: arm
    icons:
      - app: e120_16
