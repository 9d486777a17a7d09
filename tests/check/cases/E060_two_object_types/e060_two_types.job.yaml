# the job needs a duration (timer) and a cartesian_point (e060_aim) object
# expect: E060 at 4:7
kind: job
name: e060_two_types
tasks:
  - task: aim
    module: e060_aim
  - task: timer
    module: timer
post: {until: timer_done, timeout: 5}
