kind: application
name: e120_13
subsystems:
  - name: arm
    icons:
      - app: e120_14
