kind: application
name: c085
subsystems:
  - name: s
    icons: [{job: home}, {app: c085_tuned}]
# expect: E085 at 5:32
