kind: job
name: n001_one
tasks:
  - {task: step, module: c_step, set: {gain: 1}}
post: {until: c_done, timeout: 1}
