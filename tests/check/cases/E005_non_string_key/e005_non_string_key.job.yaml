# a mapping key is the integer 1, not a string
# expect: E005 at 8:1
kind: job
name: e005_non_string_key
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
1: one
