kind: application
name: e120_31
subsystems:
  - name: arm
    icons:
      - app: e120_32
