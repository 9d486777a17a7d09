kind: module
name: w003r_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: w003r_mm, type: double, mode: in-var, unit: mm}
