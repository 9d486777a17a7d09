kind: application
name: e120_16
subsystems:
  - name: arm
    icons:
      - app: e120_17
