kind: application
name: c086
subsystems:
  - name: a
    icons: [{job: c086_jw}]
  - name: b
    icons: [{job: c086_jr}]
