# the timeout is a string, not a number of seconds
# expect: E005 at 9:12
kind: job
name: e005_wrong_type
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post:
  until: timer_done
  timeout: soon
