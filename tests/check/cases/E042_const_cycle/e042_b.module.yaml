kind: module
name: e042_b
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e042_y, type: int32, mode: out-const}
  - {var: e042_x, type: int32, mode: in-const}
