kind: module
name: e051_idle
summary: A helper module for one test case.
timing: periodic
frequency: 500
ports: []
