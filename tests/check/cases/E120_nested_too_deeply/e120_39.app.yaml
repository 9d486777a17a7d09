kind: application
name: e120_39
subsystems:
  - name: arm
    icons:
      - app: e120_40
