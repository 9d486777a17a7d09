# the summary carries a custom YAML tag '!note'
# expect: E005 at 5:10
kind: job
name: e005_tag
summary: !note Wait for a second.
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
