kind: module
name: e016s_gains
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: e016s_out, type: double, mode: out-var}
modifiers:
  - {name: k, type: double, shape: 3, default: [0, 0, 0]}
