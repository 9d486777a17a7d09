kind: application
name: e120_11
subsystems:
  - name: arm
    icons:
      - app: e120_12
