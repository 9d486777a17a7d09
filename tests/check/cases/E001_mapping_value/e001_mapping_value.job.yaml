# YAML syntax error: a second ': ' in a plain value (mapping values are not allowed here)
# expect: E001 at 5:14
kind: job
name: e001_mapping_value
summary: move: then stop
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
