kind: application
name: e120_03
subsystems:
  - name: arm
    icons:
      - app: e120_04
