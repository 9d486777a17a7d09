kind: module
name: e011_dup
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e011_out, type: double, mode: out-var}
