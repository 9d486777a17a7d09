# the timer's duration is negative (its type's minimum is 0)
# expect: E017 at 8:21
kind: job
name: e017_modifier_range
tasks:
  - task: timer
    module: timer
    set: {duration: -1.0}
post: {until: timer_done, timeout: 5}
