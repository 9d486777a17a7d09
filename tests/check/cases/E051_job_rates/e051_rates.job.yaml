# the job's rates 333 Hz and 500 Hz need a 166500 Hz base tick (the limit is 10000 Hz)
# expect: E051 at 4:7
kind: job
name: e051_rates
tasks:
  - task: idle
    module: e051_idle
  - task: timer
    module: timer
    frequency: 333
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
