# the module builds from a C file that is not there
# expect: E026 at 4:7
kind: module
name: e026_mod
summary: its source is missing
timing: periodic
frequency: 100
ports:
  - {var: e026_done, type: bool, mode: out-var}
build:
  sources: [e026_mod.c]
