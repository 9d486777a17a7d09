kind: application
name: e120_36
subsystems:
  - name: arm
    icons:
      - app: e120_37
