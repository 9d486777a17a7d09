kind: application
name: e120_33
subsystems:
  - name: arm
    icons:
      - app: e120_34
