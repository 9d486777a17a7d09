kind: application
name: e120_23
subsystems:
  - name: arm
    icons:
      - app: e120_24
