# the document has no 'kind' key
# expect: E002 at 3:1
name: e002_no_kind
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
