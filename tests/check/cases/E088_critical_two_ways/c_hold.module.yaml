kind: module
name: c_hold
summary: a critical task, like a robot interface
timing: periodic
frequency: 100
critical: true
ports:
  - {var: y, type: double, mode: out-var}
modifiers:
  - {name: gain, type: double, default: 1}
