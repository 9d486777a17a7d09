kind: application
name: e120_04
subsystems:
  - name: arm
    icons:
      - app: e120_05
