kind: application
name: e120_64
subsystems:
  - name: arm
    icons:
      - job: home
