kind: application
name: e120_44
subsystems:
  - name: arm
    icons:
      - app: e120_45
