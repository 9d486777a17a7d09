kind: application
name: e120_20
subsystems:
  - name: arm
    icons:
      - app: e120_21
