kind: module
name: c081_d
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: double, mode: out-var}
  - {var: c081_done, type: bool, mode: out-var}
