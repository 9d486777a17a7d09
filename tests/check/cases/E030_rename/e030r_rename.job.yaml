# a rename puts an output on 'timer_done', which the timer already writes
# expect: E030 at 11:25
kind: job
name: e030r_rename
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: flag
    module: e030r_flag
    rename: {e030r_out: timer_done}
post: {until: timer_done, timeout: 5}
