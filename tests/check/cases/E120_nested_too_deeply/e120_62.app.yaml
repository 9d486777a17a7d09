kind: application
name: e120_62
subsystems:
  - name: arm
    icons:
      - app: e120_63
