# tasks 'a' and 'b' both write state variable 'e030_v' (two out-var ports)
# expect: E030 at 8:11
kind: job
name: e030_two_writers
tasks:
  - task: a
    module: e030_a
  - task: b
    module: e030_b
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
