# a task names the module 'e010_nosuch', which is not on the search path
# expect: E010 at 8:13
kind: job
name: e010_unknown_module
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
  - task: other
    module: e010_nosuch
post: {until: timer_done, timeout: 5}
