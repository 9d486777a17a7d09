# YAML syntax error: the file holds a second document after '---'
# expect: E001 at 8:1
kind: job
name: e001_two_documents
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
---
kind: job
name: e001_other
