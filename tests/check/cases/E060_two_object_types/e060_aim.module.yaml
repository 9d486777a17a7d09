kind: module
name: e060_aim
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports: []
modifiers:
  - {name: target, object: cartesian_point}
