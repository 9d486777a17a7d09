# two tasks are named 'timer'
# expect: E040 at 9:11
kind: job
name: e040_dup_task
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: timer
    module: e040_idle
post: {until: timer_done, timeout: 5}
