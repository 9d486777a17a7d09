kind: module
name: e037_w
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: x, type: double, mode: out-var}
  - {var: e037_done, type: bool, mode: out-var}
