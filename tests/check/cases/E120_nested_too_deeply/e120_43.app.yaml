kind: application
name: e120_43
subsystems:
  - name: arm
    icons:
      - app: e120_44
