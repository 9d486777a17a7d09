# the task frequency is negative
# expect: E005 at 8:16
kind: job
name: e005_negative_frequency
tasks:
  - task: timer
    module: timer
    frequency: -50
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
