kind: application
name: e120_19
subsystems:
  - name: arm
    icons:
      - app: e120_20
