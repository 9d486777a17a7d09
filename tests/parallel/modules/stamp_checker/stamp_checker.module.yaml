# yaml-language-server: $schema=../../../../schemas/module.schema.json
kind: module
name: stamp_checker
summary: >-
  Test-only: reads the 64-element stamp vector every cycle and counts the cycles in which its
  elements were not all equal (a torn read of the shared state variable table).
timing: periodic
frequency: 1000
ports:
  - {var: stamp, type: double, shape: 64, mode: in-var, summary: The vector written by stamp_writer.}
  - {var: torn, type: int32, mode: out-var, summary: Cycles in which stamp was seen torn (must stay 0).}
  - {var: checked, type: int32, mode: out-var, summary: Cycles checked so far.}
build:
  sources: [stamp_checker.c]
