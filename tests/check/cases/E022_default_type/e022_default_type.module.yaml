# the default of modifier 'k' (an int32) is a string
# expect: E022 at 11:37
kind: module
name: e022_default_type
summary: A module with one badly declared modifier.
timing: periodic
frequency: 100
ports:
  - {var: e022_default_type_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: int32, default: many}
