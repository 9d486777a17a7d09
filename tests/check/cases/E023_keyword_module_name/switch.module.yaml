# 'switch' is a C keyword, which cannot name a module
# expect: E023 at 4:7
kind: module
name: switch
summary: a C keyword
timing: periodic
frequency: 100
ports:
  - {var: e023k_done, type: bool, mode: out-var}
