# one file listed twice, as 'e132_twice.c' and './e132_twice.c'
# expect: E132 at 11:27
kind: module
name: e132_twice
summary: lists its source twice
timing: periodic
frequency: 100
ports:
  - {var: e132_done, type: bool, mode: out-var}
build:
  sources: [e132_twice.c, ./e132_twice.c]
