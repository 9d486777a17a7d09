kind: application
name: c087
subsystems:
  - name: s
    icons:
      - job: c087_one
      - job: c087_two
