kind: application
name: e120_55
subsystems:
  - name: arm
    icons:
      - app: e120_56
