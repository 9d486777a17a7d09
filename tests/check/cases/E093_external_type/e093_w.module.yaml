kind: module
name: e093_w
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: v, type: double, mode: out-var}
  - {var: e093_wdone, type: bool, mode: out-var}
