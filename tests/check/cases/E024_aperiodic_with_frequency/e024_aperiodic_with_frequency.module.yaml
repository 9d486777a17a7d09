# an aperiodic module has a frequency
# expect: E024 at 4:7
kind: module
name: e024_aperiodic_with_frequency
summary: A module with inconsistent timing.
timing: aperiodic
frequency: 100
event: e024_go
ports:
  - {var: e024_go, type: bool, mode: in-var}
