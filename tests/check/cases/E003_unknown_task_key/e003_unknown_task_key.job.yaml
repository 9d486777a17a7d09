# a task has the misspelled key 'frequncy'
# expect: E003 at 8:5
kind: job
name: e003_unknown_task_key
tasks:
  - task: timer
    module: timer
    frequncy: 50
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
