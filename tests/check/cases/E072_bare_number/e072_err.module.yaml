kind: module
name: e072_err
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e072_err, type: double, mode: out-var}
  - {var: e072_vec, type: double, shape: 3, mode: out-var}
