kind: module
name: c086_w
summary: writes x every cycle
timing: periodic
frequency: 100
ports:
  - {var: x, type: double, mode: out-var}
  - {var: c086_wdone, type: bool, mode: out-var}
