# task 'gain' does not set modifier 'k', which has no default
# expect: E018 at 6:11
kind: job
name: e018_modifier_not_set
tasks:
  - task: gain
    module: e018_gain
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
