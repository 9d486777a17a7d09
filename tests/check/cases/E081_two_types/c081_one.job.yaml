kind: job
name: c081_one
tasks:
  - {task: a, module: c081_d}
post: {until: c081_done, timeout: 1}
