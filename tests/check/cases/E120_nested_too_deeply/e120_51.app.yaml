kind: application
name: e120_51
subsystems:
  - name: arm
    icons:
      - app: e120_52
