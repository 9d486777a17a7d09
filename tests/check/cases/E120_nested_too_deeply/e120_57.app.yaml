kind: application
name: e120_57
subsystems:
  - name: arm
    icons:
      - app: e120_58
