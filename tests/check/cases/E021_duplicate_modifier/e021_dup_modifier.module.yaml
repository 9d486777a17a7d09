# the module declares modifier 'k' twice
# expect: E021 at 12:12
kind: module
name: e021_dup_modifier
summary: A module with two modifiers named k.
timing: periodic
frequency: 100
ports:
  - {var: e021_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: double, default: 1.0}
  - {name: k, type: int32, default: 2}
