kind: module
name: e031_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e031_v, type: double, mode: in-const}
