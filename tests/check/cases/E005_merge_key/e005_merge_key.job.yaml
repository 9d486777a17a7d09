# the post-condition uses a YAML merge key '<<'
# expect: E005 at 7:8
kind: job
name: e005_merge_key
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {<<: {}, until: timer_done, timeout: 5}
