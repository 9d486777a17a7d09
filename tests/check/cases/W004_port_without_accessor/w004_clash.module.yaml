# the port 'init' would have the accessor w004_clash_init, the name of the module's Init routine
# expect: W004 at 10:11
kind: module
name: w004_clash
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports:
  - {var: q, type: double, mode: in-var}
  - {var: init, type: double, mode: out-var}
