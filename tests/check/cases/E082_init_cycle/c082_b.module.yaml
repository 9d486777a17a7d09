kind: module
name: c082_b
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: c2, type: int32, mode: out-const}
  - {var: c1, type: int32, mode: in-const}
  - {var: c082_bdone, type: bool, mode: out-var}
