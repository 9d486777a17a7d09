kind: application
name: e120_28
subsystems:
  - name: arm
    icons:
      - app: e120_29
