# state variable 'e035_v' has shape [3] for its writer and scalar for its reader
# expect: E035 at 8:11
kind: job
name: e035_shapes
tasks:
  - task: src
    module: e035_src
  - task: dst
    module: e035_dst
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
