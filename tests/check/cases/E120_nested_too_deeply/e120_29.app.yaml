kind: application
name: e120_29
subsystems:
  - name: arm
    icons:
      - app: e120_30
