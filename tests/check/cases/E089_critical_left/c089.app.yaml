kind: application
name: c089
subsystems:
  - name: s
    icons:
      - job: c089_one
      - job: c089_two
# expect: E089 at 7:14
