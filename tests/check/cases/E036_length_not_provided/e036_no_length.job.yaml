# port 'e036_v' has length E036_N, which no task provides
# expect: E036 at 6:11
kind: job
name: e036_no_length
tasks:
  - task: vec
    module: e036_vec
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
