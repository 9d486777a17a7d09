kind: application
name: c088
subsystems:
  - name: s
    icons:
      - job: c088_one
      - job: c088_two
