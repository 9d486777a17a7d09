# the document kind 'jbo' is misspelled
# expect: E002 at 3:7
kind: jbo
name: e002_unknown_kind
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
