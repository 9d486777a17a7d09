kind: module
name: e031b_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e031b_v, type: double, mode: in-both}
