kind: module
name: e040_idle
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports: []
