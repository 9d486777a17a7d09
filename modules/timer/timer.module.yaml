# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: timer
summary: Raises timer_done once a duration has passed since the job started.
timing: periodic
frequency: 100
ports:
  - {var: timer_done, type: bool, mode: out-var}
modifiers:
  - {name: duration, object: duration, summary: How long to wait.}
build:
  sources: [timer.c]
