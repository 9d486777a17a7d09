kind: module
name: c087_w
summary: gives k at Init
timing: periodic
frequency: 100
ports:
  - {var: k, type: double, mode: out-const}
modifiers:
  - {name: value, type: double, default: 1}
