# module 'e041_idle' is used by two tasks
# expect: E041 at 9:13
kind: job
name: e041_module_twice
tasks:
  - task: one
    module: e041_idle
  - task: two
    module: e041_idle
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
