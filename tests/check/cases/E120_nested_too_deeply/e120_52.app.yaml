kind: application
name: e120_52
subsystems:
  - name: arm
    icons:
      - app: e120_53
