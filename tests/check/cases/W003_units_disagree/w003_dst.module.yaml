kind: module
name: w003_dst
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: w003_angle, type: double, mode: in-var, unit: deg}
