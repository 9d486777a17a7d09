kind: application
name: e120_30
subsystems:
  - name: arm
    icons:
      - app: e120_31
