# the task name 'timer-1' is not an identifier (it has a '-')
# expect: E005 at 6:11
kind: job
name: e005_bad_identifier
tasks:
  - task: timer-1
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
