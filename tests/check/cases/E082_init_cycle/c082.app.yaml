kind: application
name: c082
subsystems:
  - name: sa
    icons: [{job: c082_ja}]
  - name: sb
    icons: [{job: c082_jb}]
# expect: E082 at 2:7
