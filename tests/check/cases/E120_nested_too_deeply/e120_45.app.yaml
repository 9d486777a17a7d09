kind: application
name: e120_45
subsystems:
  - name: arm
    icons:
      - app: e120_46
