kind: module
name: c_step
summary: ends a job
timing: periodic
frequency: 100
ports:
  - {var: c_done, type: bool, mode: out-var}
modifiers:
  - {name: gain, type: double, default: 1}
