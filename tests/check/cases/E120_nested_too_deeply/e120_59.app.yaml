kind: application
name: e120_59
subsystems:
  - name: arm
    icons:
      - app: e120_60
