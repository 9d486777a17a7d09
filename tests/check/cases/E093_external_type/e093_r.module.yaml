kind: module
name: e093_r
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: int32, mode: in-var}
  - {var: e093_rdone, type: bool, mode: out-var}
