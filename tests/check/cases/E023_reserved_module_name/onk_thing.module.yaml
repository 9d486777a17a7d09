# module names starting with 'onk' belong to the runtime
# expect: E023 at 4:7
kind: module
name: onk_thing
summary: clashes with the runtime's prefix
timing: periodic
frequency: 100
ports:
  - {var: e023_done, type: bool, mode: out-var}
