# the post-condition, written as a folded block, has the operator '=<'
# expect: E070 at 11:16
kind: job
name: e070_block
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: >-
    timer_done =< 1
  timeout: 5
