kind: job
name: e093_read
external: [v]
tasks:
  - {task: r, module: e093_r}
post: {until: e093_rdone, timeout: 1}
