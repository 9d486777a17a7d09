# the timer's duration (a double) is set to a string
# expect: E016 at 8:21
kind: job
name: e016_modifier_type
tasks:
  - task: timer
    module: timer
    set: {duration: soon}
post: {until: timer_done, timeout: 5}
