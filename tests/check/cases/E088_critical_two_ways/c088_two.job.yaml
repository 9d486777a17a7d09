kind: job
name: c088_two
tasks:
  - {task: robot, module: c_hold, set: {gain: 2}}
  - {task: step, module: c_step}
post: {until: c_done, timeout: 1}
# expect: E088 at 4:12
# check: c088.app.yaml
