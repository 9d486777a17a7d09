kind: application
name: e120_40
subsystems:
  - name: arm
    icons:
      - app: e120_41
