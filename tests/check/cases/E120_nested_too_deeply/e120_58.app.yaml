kind: application
name: e120_58
subsystems:
  - name: arm
    icons:
      - app: e120_59
