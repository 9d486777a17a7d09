kind: job
name: c086_jr
external: [x]
tasks:
  - task: r
    module: c086_r
post: {until: c086_rdone, timeout: 1}
# expect: E086 at 5:11
# check: c086.app.yaml
