kind: application
name: e120_42
subsystems:
  - name: arm
    icons:
      - app: e120_43
