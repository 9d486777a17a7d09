kind: module
name: w003_src
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: w003_angle, type: double, mode: out-var, unit: rad}
