# modifier 'k' has min 10 above max 1
# expect: E022 at 11:12
kind: module
name: e022_min_above_max
summary: A module with one badly declared modifier.
timing: periodic
frequency: 100
ports:
  - {var: e022_min_above_max_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: double, default: 5.0, min: 10, max: 1}
