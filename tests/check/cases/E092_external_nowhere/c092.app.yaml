kind: application
name: c092
subsystems:
  - name: s
    icons: [{job: c092_j}]
  - name: t
    rename: {c092_done: t_done}
    icons: [{job: c092_j}]
# expect: E092 at 4:11
