# state variable 'e034_v' is double for its writer and int32 for its reader
# expect: E034 at 8:11
kind: job
name: e034_types
tasks:
  - task: src
    module: e034_src
  - task: dst
    module: e034_dst
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
