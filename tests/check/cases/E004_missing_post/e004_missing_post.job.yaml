# the job has no 'post' (post-condition)
# expect: E004 at 3:1
kind: job
name: e004_missing_post
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
