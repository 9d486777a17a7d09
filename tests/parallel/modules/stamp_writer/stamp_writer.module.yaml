# yaml-language-server: $schema=../../../../schemas/module.schema.json
kind: module
name: stamp_writer
summary: >-
  Test-only: writes a vector of 64 doubles, every element equal to its cycle count, every cycle.
  A reader that ever sees two different elements has seen a torn (half-copied) state.
timing: periodic
frequency: 1000
ports:
  - {var: stamp, type: double, shape: 64, mode: out-var, summary: Every element = the number of cycles so far.}
build:
  sources: [stamp_writer.c]
