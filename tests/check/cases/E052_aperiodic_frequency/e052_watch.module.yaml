kind: module
name: e052_watch
summary: A helper module for one test case.
timing: aperiodic
event: timer_done
ports:
  - {var: timer_done, type: bool, mode: in-var}
