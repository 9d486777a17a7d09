kind: job
name: c089_one
tasks:
  - {task: robot, module: c_hold}
  - {task: step, module: c_step}
post: {until: c_done, timeout: 1}
