# task 'watch' is aperiodic but is given a frequency
# expect: E052 at 11:16
kind: job
name: e052_aperiodic
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: watch
    module: e052_watch
    frequency: 10
post: {until: timer_done, timeout: 5}
