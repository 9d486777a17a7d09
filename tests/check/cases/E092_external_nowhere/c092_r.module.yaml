kind: module
name: c092_r
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: double, mode: in-var}
  - {var: c092_done, type: bool, mode: out-var}
