kind: module
name: e030c_a
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e030c_v, type: double, mode: out-const}
