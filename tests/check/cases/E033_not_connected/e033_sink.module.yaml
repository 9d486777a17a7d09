kind: module
name: e033_sink
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e033_cmd, type: double, mode: in-var}
