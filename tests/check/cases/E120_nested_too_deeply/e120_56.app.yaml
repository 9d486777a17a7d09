kind: application
name: e120_56
subsystems:
  - name: arm
    icons:
      - app: e120_57
