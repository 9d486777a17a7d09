kind: job
name: e069_forever
tasks:
  - {task: m, module: e069_m}
post: {until: never, timeout: 60}
