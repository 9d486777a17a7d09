kind: job
name: c081_two
tasks:
  - {task: a, module: c081_i}
post: {until: c081_done, timeout: 1}
