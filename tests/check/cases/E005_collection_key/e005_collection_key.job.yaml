# a mapping key is a list (a complex '?' key), not a string
# expect: E005 at 8:3
kind: job
name: e005_collection_key
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
? [a, b]
: c
