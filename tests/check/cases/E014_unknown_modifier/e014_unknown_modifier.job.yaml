# the timer task sets 'duraton', which module timer does not declare
# expect: E014 at 8:11
kind: job
name: e014_unknown_modifier
tasks:
  - task: timer
    module: timer
    set: {duraton: 1.0}
post: {until: timer_done, timeout: 5}
