# evil.c is a link to /etc/passwd, which lies outside the module's folder
# expect: E130 at 11:13
kind: module
name: e130_link
summary: builds from a link that leads outside its folder
timing: periodic
frequency: 100
ports:
  - {var: e130_done, type: bool, mode: out-var}
build:
  sources: [evil.c]
