# an aperiodic module has no wake-up event
# expect: E024 at 4:7
kind: module
name: e024_aperiodic_no_event
summary: A module with inconsistent timing.
timing: aperiodic
ports:
  - {var: e024_go, type: bool, mode: in-var}
