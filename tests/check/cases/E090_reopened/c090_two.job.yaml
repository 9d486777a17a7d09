kind: job
name: c090_two
tasks:
  - {task: step, module: c_step}
  - {task: log, module: c_log, frequency: 50}
post: {until: c_done, timeout: 1}
# expect: E090 at 5:12
# check: c090.app.yaml
