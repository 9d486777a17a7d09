kind: module
name: e036c_count
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: E036C_N, type: int32, mode: out-var}
