kind: application
name: e120_07
subsystems:
  - name: arm
    icons:
      - app: e120_08
