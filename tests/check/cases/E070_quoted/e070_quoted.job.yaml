# the quoted post-condition has the operator '>>'
# expect: E070 at 10:23
kind: job
name: e070_quoted
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
post:
  until: "timer_done >> 1"
  timeout: 5
