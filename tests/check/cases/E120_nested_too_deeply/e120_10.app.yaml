kind: application
name: e120_10
subsystems:
  - name: arm
    icons:
      - app: e120_11
