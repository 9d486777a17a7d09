# the timer task renames port 'timer_dne', which module timer does not have
# expect: E015 at 9:14
kind: job
name: e015_rename_unknown_port
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
    rename: {timer_dne: finished}
post: {until: timer_done, timeout: 5}
