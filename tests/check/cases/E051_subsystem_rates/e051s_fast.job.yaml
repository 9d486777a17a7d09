kind: job
name: e051s_fast
tasks:
  - {task: timer, module: timer, frequency: 500, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
