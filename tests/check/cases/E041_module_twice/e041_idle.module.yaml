kind: module
name: e041_idle
summary: A helper module for one test case.
timing: periodic
frequency: 100
ports: []
