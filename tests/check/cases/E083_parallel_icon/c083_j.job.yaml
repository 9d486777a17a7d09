kind: job
name: c083_j
tasks:
  - {task: m, module: c083_m}
post: {until: c083_done, timeout: 1}
