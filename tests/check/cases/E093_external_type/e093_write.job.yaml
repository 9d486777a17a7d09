kind: job
name: e093_write
tasks:
  - {task: w, module: e093_w}
post: {until: e093_wdone, timeout: 1}
