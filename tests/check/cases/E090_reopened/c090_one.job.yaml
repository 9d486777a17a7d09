kind: job
name: c090_one
tasks:
  - {task: step, module: c_step}
  - {task: log, module: c_log, frequency: 100}
post: {until: c_done, timeout: 1}
