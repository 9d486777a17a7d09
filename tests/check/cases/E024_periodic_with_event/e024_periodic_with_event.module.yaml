# a periodic module names a wake-up event
# expect: E024 at 4:7
kind: module
name: e024_periodic_with_event
summary: A module with inconsistent timing.
timing: periodic
frequency: 100
event: e024_go
ports:
  - {var: e024_go, type: bool, mode: in-var}
