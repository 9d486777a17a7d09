kind: application
name: n001
subsystems:
  - name: s
    icons:
      - job: n001_one
      - job: n001_two
