kind: job
name: w002_read
external: [v]
tasks:
  - {task: r, module: w002_r}
post: {until: w002_done, timeout: 1}
