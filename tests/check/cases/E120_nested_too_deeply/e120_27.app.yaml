kind: application
name: e120_27
subsystems:
  - name: arm
    icons:
      - app: e120_28
