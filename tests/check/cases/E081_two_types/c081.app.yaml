kind: application
name: c081
subsystems:
  - name: s
    icons: [{job: c081_one}, {job: c081_two}]
# expect: E081 at 5:36
