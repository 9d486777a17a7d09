# a frequency of 1e-12 Hz: its base tick would not fit the program's 64-bit nanoseconds
# expect: E005 at 8:16
kind: job
name: e005_frequency_too_low
tasks:
  - task: timer
    module: timer
    frequency: 1e-12
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
