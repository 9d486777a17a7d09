# a rename connects the task's output to its own input 'e032_in'
# expect: E032 at 8:24
kind: job
name: e032_self
tasks:
  - task: loop
    module: e032_loop
    rename: {e032_out: e032_in}
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
