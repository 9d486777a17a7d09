# tasks 'a' and 'b' each read at Init a const that the other writes
# expect: E042 at 6:11
kind: job
name: e042_cycle
tasks:
  - task: a
    module: e042_a
  - task: b
    module: e042_b
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
