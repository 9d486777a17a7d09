kind: application
name: e120_01
subsystems:
  - name: arm
    icons:
      - app: e120_02
