# the length E036C_N of port 'e036c_v' is written by an out-var, not an integer out-const
# expect: E036 at 8:11
kind: job
name: e036c_not_const
tasks:
  - task: count
    module: e036c_count
  - task: vec
    module: e036c_vec
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
