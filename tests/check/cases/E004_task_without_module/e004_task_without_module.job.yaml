# a task has no 'module'
# expect: E004 at 6:5
kind: job
name: e004_task_without_module
tasks:
  - task: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
