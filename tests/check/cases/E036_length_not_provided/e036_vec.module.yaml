kind: module
name: e036_vec
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e036_v, type: double, shape: E036_N, mode: out-var}
