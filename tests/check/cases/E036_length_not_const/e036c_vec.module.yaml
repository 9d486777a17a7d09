kind: module
name: e036c_vec
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e036c_v, type: double, shape: E036C_N, mode: out-var}
