kind: application
name: e120_35
subsystems:
  - name: arm
    icons:
      - app: e120_36
