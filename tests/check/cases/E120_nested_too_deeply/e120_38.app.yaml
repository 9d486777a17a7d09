kind: application
name: e120_38
subsystems:
  - name: arm
    icons:
      - app: e120_39
