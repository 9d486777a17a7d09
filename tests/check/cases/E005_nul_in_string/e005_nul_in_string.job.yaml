# a string modifier holding a NUL, which would cut the C string short
# expect: E005 at 8:17
kind: job
name: e005_nul_in_string
tasks:
  - task: log
    module: logger
    set: {file: "run\0.csv"}
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
