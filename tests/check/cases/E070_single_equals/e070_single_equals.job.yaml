# the post-condition uses '=' where '==' is meant
# expect: E070 at 10:21
kind: job
name: e070_single_equals
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: timer_done = true
  timeout: 5
