kind: application
name: e120_47
subsystems:
  - name: arm
    icons:
      - app: e120_48
