kind: module
name: e035_src
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e035_v, type: double, shape: 3, mode: out-var}
