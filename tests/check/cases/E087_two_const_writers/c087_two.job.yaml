kind: job
name: c087_two
tasks:
  - {task: r, module: c087_r}
  - {task: w2, module: c087_w, set: {value: 2}}
post: {until: c087_done, timeout: 1}
# expect: E087 at 5:12
# check: c087.app.yaml
