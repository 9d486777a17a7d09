kind: application
name: e120_34
subsystems:
  - name: arm
    icons:
      - app: e120_35
