kind: module
name: e030_b
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e030_v, type: double, mode: out-var}
