kind: module
name: e035_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e035_v, type: double, mode: in-var}
