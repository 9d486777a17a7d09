kind: application
name: e120_09
subsystems:
  - name: arm
    icons:
      - app: e120_10
