kind: application
name: e120_32
subsystems:
  - name: arm
    icons:
      - app: e120_33
