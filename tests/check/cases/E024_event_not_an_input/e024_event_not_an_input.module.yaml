# the event 'e024_ready' names an out-var port, not an in-var or in-both port
# expect: E024 at 7:8
kind: module
name: e024_event_not_an_input
summary: A module with inconsistent timing.
timing: aperiodic
event: e024_ready
ports:
  - {var: e024_go, type: bool, mode: in-var}
  - {var: e024_ready, type: bool, mode: out-var}
