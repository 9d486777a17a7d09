kind: application
name: e120_02
subsystems:
  - name: arm
    icons:
      - app: e120_03
