# the post-condition names 'timer_dne', which no task writes
# expect: E071 at 10:10
kind: job
name: e071_unknown
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: timer_dne
  timeout: 5
