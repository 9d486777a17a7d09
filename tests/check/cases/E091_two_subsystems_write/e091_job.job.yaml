kind: job
name: e091_job
tasks:
  - {task: w, module: e091_w}
post: {until: e091_done, timeout: 1}
