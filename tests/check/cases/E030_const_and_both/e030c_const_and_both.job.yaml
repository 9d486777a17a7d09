# an out-const and an out-both port both write state variable 'e030c_v'
# expect: E030 at 8:11
kind: job
name: e030c_const_and_both
tasks:
  - task: a
    module: e030c_a
  - task: b
    module: e030c_b
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
