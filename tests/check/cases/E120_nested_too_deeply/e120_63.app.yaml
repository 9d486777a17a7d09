kind: application
name: e120_63
subsystems:
  - name: arm
    icons:
      - app: e120_64
