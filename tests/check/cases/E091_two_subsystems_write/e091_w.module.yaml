kind: module
name: e091_w
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: double, mode: out-var}
  - {var: e091_done, type: bool, mode: out-var}
