# a periodic module has no default frequency
# expect: E024 at 4:7
kind: module
name: e024_periodic_no_frequency
summary: A module with inconsistent timing.
timing: periodic
ports:
  - {var: e024_out, type: double, mode: out-var}
