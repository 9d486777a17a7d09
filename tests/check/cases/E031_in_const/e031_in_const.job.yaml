# an in-const input reads 'e031_v', which only an out-var writes
# expect: E031 at 8:11
kind: job
name: e031_in_const
tasks:
  - task: src
    module: e031_src
  - task: dst
    module: e031_dst
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
