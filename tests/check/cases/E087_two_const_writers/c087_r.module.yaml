kind: module
name: c087_r
summary: reads k once, at Init
timing: periodic
frequency: 100
ports:
  - {var: k, type: double, mode: in-const}
  - {var: c087_done, type: bool, mode: out-var}
