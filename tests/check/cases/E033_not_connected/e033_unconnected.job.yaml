# input 'e033_cmd' of task 'sink' has no writer in the job
# expect: E033 at 6:11
kind: job
name: e033_unconnected
tasks:
  - task: sink
    module: e033_sink
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
