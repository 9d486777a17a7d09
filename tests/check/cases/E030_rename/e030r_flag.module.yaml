kind: module
name: e030r_flag
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e030r_out, type: bool, mode: out-var}
