kind: application
name: e120_25
subsystems:
  - name: arm
    icons:
      - app: e120_26
