# state variable 'w003_angle' is in rad for its writer and in deg for its reader
# expect: W003 at 8:11
kind: job
name: w003_units
tasks:
  - task: src
    module: w003_src
  - task: dst
    module: w003_dst
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
