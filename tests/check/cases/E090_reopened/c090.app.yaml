kind: application
name: c090
subsystems:
  - name: s
    icons:
      - job: c090_one
      - job: c090_two
