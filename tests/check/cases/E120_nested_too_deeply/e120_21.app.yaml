kind: application
name: e120_21
subsystems:
  - name: arm
    icons:
      - app: e120_22
