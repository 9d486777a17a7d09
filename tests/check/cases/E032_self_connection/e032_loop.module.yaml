kind: module
name: e032_loop
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e032_in, type: double, mode: in-var}
  - {var: e032_out, type: double, mode: out-var}
