kind: module
name: c081_i
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: int32, mode: out-var}
  - {var: c081_done, type: bool, mode: out-var}
