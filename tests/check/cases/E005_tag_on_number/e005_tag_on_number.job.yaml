# the timeout carries a custom YAML tag '!seconds'
# expect: E005 at 9:12
kind: job
name: e005_tag_on_number
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post:
  until: timer_done
  timeout: !seconds 5
