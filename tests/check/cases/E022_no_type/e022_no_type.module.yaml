# modifier 'k' has neither a type nor an object
# expect: E022 at 11:12
kind: module
name: e022_no_type
summary: A module with one badly declared modifier.
timing: periodic
frequency: 100
ports:
  - {var: e022_no_type_out, type: double, mode: out-var}
modifiers:
  - {name: k, default: 1.0}
