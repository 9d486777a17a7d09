kind: application
name: e120_22
subsystems:
  - name: arm
    icons:
      - app: e120_23
