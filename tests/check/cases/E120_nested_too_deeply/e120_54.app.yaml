kind: application
name: e120_54
subsystems:
  - name: arm
    icons:
      - app: e120_55
