kind: job
name: n001_two
tasks:
  - {task: step, module: c_step, set: {gain: 2}}
post: {until: c_done, timeout: 1}
# expect: N001 at 4:12
# check: n001.app.yaml
