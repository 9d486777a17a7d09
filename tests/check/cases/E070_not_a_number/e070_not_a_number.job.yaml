# the post-condition compares with 'yes', which is neither a number nor true/false
# expect: E070 at 10:24
kind: job
name: e070_not_a_number
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: timer_done == yes
  timeout: 5
