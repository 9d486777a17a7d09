kind: application
name: e120_50
subsystems:
  - name: arm
    icons:
      - app: e120_51
