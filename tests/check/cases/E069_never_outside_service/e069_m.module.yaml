kind: module
name: e069_m
summary: test module
timing: periodic
frequency: 100
ports:
  - {var: e069_v, type: double, mode: out-var}
