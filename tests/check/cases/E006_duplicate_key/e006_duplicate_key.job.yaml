# the post-condition has 'timeout' twice
# expect: E006 at 10:3
kind: job
name: e006_duplicate_key
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post:
  until: timer_done
  timeout: 5
  timeout: 10
