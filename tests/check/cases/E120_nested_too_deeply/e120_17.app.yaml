kind: application
name: e120_17
subsystems:
  - name: arm
    icons:
      - app: e120_18
