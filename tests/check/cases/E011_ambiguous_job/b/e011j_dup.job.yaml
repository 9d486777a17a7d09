kind: job
name: e011j_dup
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
