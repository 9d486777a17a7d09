kind: application
name: e120_37
subsystems:
  - name: arm
    icons:
      - app: e120_38
