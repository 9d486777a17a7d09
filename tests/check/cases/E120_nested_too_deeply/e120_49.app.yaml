kind: application
name: e120_49
subsystems:
  - name: arm
    icons:
      - app: e120_50
