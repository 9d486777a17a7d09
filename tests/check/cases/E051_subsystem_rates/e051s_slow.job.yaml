kind: job
name: e051s_slow
tasks:
  - {task: timer, module: timer, frequency: 333, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
