kind: application
name: e120_53
subsystems:
  - name: arm
    icons:
      - app: e120_54
