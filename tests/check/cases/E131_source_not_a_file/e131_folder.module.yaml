# the source d.c is a folder
# expect: E131 at 11:13
kind: module
name: e131_folder
summary: builds from a folder
timing: periodic
frequency: 100
ports:
  - {var: e131_done, type: bool, mode: out-var}
build:
  sources: [d.c]
