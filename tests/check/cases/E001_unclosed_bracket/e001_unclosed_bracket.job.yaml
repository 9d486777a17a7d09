# YAML syntax error: the flow mapping of the task is not closed before the next key
# expect: E001 at 7:1
kind: job
name: e001_unclosed_bracket
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
