kind: application
name: e120_06
subsystems:
  - name: arm
    icons:
      - app: e120_07
