kind: application
name: e120_26
subsystems:
  - name: arm
    icons:
      - app: e120_27
