kind: application
name: c083_pair
subsystems:
  - name: one
    icons: [{job: c083_j}]
  - name: two
    rename: {c083_done: c083_done2}
    icons: [{job: c083_j}]
