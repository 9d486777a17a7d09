# a source that lies outside the module's folder, written with '..'
# expect: E130 at 11:18
kind: module
name: e130_outside
summary: builds from a file outside its folder
timing: periodic
frequency: 100
ports:
  - {var: e130_done, type: bool, mode: out-var}
build:
  sources: [m.c, ../shared.c]
