# module 'e011_dup' is defined in two folders of ONIKA_PATH (a/ and b/)
# expect: E011 at 9:13
# onika-path: a b
kind: job
name: e011_ambiguous_module
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
  - task: dup
    module: e011_dup
post: {until: timer_done, timeout: 5}
