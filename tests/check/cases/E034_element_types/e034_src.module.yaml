kind: module
name: e034_src
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e034_v, type: double, mode: out-var}
