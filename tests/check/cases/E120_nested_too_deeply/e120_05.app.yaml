kind: application
name: e120_05
subsystems:
  - name: arm
    icons:
      - app: e120_06
