# the task frequency is the non-finite number .nan
# expect: E005 at 8:16
kind: job
name: e005_nan
tasks:
  - task: timer
    module: timer
    frequency: .nan
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
