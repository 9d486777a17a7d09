kind: module
name: w003r_src
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: w003r_length, type: double, mode: out-var, unit: m}
