kind: application
name: e120_12
subsystems:
  - name: arm
    icons:
      - app: e120_13
