kind: application
name: e120_46
subsystems:
  - name: arm
    icons:
      - app: e120_47
