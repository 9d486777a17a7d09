kind: job
name: c087_one
tasks:
  - {task: r, module: c087_r}
  - {task: w1, module: c087_w, set: {value: 1}}
post: {until: c087_done, timeout: 1}
