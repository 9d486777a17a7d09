kind: application
name: e121_5
subsystems:
  - name: arm
    icons:
      - job: home
