# a modifier of shape [3] is set to a list of 2 values
# expect: E016 at 8:14
kind: job
name: e016s_modifier_shape
tasks:
  - task: gains
    module: e016s_gains
    set: {k: [1.0, 2.0]}
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
