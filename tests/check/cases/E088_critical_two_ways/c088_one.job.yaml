kind: job
name: c088_one
tasks:
  - {task: robot, module: c_hold, set: {gain: 1}}
  - {task: step, module: c_step}
post: {until: c_done, timeout: 1}
