# the post-condition compares the bool 'timer_done' with the number 1
# expect: E072 at 10:10
kind: job
name: e072_bool_number
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: timer_done == 1
  timeout: 5
