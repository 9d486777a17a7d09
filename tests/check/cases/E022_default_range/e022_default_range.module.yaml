# the default of modifier 'k' is above its max
# expect: E022 at 11:38
kind: module
name: e022_default_range
summary: A module with one badly declared modifier.
timing: periodic
frequency: 100
ports:
  - {var: e022_default_range_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: double, default: 20.0, min: 0, max: 10}
