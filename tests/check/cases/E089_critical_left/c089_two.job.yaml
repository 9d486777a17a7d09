kind: job
name: c089_two
tasks:
  - {task: step, module: c_step}
post: {until: c_done, timeout: 1}
