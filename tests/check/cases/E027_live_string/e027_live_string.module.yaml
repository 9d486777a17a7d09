# a string modifier cannot be live: the operator's set changes only numbers and bools
# expect: E027 at 13:45
kind: module
name: e027_live_string
summary: A module that says it reads a string in every cycle.
timing: periodic
frequency: 100
ports:
  - {var: e027_live_string_out, type: double, mode: out-var}
modifiers:
  - {name: gain, type: double, default: 1.0, live: true}
  - {name: enabled, type: bool, default: true, live: true}
  - {name: label, type: string, default: x, live: true}
