# the module has two ports on state variable 'e020_q'
# expect: E020 at 10:11
kind: module
name: e020_two_ports
summary: Reads e020_q at Init and every cycle, as two ports.
timing: periodic
frequency: 100
ports:
  - {var: e020_q, type: double, mode: in-const}
  - {var: e020_q, type: double, mode: in-var}
