# 1e-999 is too small for a double: it would be read as 0
# expect: E005 at 6:50
kind: job
name: e005_tiny_number
tasks:
  - {task: timer, module: timer, set: {duration: 1e-999}}
post: {until: timer_done, timeout: 5}
