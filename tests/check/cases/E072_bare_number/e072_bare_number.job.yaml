# the bare post-condition 'e072_err' is a double, not a bool
# expect: E072 at 12:10
kind: job
name: e072_bare_number
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: err
    module: e072_err
post:
  until: e072_err
  timeout: 5
