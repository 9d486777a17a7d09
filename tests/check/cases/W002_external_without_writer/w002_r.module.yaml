kind: module
name: w002_r
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: double, mode: in-var}
  - {var: w002_done, type: bool, mode: out-var}
