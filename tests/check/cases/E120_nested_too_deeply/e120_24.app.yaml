kind: application
name: e120_24
subsystems:
  - name: arm
    icons:
      - app: e120_25
