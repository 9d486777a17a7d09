kind: application
name: e120_61
subsystems:
  - name: arm
    icons:
      - app: e120_62
