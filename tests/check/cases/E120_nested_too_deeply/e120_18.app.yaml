kind: application
name: e120_18
subsystems:
  - name: arm
    icons:
      - app: e120_19
