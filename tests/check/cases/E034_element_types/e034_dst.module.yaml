kind: module
name: e034_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e034_v, type: int32, mode: in-var}
