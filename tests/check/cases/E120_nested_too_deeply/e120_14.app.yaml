kind: application
name: e120_14
subsystems:
  - name: arm
    icons:
      - app: e120_15
