# cycle is what a task runs: it cannot be left out
# expect: E171 at 11:22
kind: module
name: e171_omit_cycle
summary: A module that says it has no cycle routine.
timing: periodic
frequency: 100
ports:
  - {var: e171_omit_cycle_out, type: double, mode: out-var}
build:
  omit: [off, clear, cycle]
  sources: [e171_omit_cycle.c]
