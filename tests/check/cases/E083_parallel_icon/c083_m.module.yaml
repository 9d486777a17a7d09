kind: module
name: c083_m
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: c083_done, type: bool, mode: out-var}
