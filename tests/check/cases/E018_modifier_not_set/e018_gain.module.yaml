kind: module
name: e018_gain
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e018_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: double}
