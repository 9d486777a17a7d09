# the post-condition compares the bool 'timer_done' with '<'
# expect: E072 at 10:10
kind: job
name: e072_bool_ordered
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: timer_done < 1
  timeout: 5
