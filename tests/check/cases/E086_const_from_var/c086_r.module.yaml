kind: module
name: c086_r
summary: reads x once, at Init
timing: periodic
frequency: 100
ports:
  - {var: x, type: double, mode: in-const}
  - {var: c086_rdone, type: bool, mode: out-var}
