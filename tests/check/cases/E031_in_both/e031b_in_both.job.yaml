# an in-both input reads 'e031b_v', which only an out-var writes
# expect: E031 at 8:11
kind: job
name: e031b_in_both
tasks:
  - task: src
    module: e031b_src
  - task: dst
    module: e031b_dst
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
