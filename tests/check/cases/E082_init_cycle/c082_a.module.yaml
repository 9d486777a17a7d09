kind: module
name: c082_a
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: c1, type: int32, mode: out-const}
  - {var: c2, type: int32, mode: in-const}
  - {var: c082_adone, type: bool, mode: out-var}
