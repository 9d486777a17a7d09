kind: application
name: e120_08
subsystems:
  - name: arm
    icons:
      - app: e120_09
