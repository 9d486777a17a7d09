# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: fault
summary: >-
  Test-only fault injection: passes x_in to x_out (put it in a signal path, e.g. between a
  controller's torques and the robot) and, as its modifier `kind` says, fails in Init, fails in
  Cycle (recoverably or not), fails in Clear, writes NaN or Inf, overruns its period or hangs.
timing: periodic
frequency: 500
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: x_in, type: double, shape: NDOF, mode: in-var, summary: The values passed through.}
  - {var: x_out, type: double, shape: NDOF, mode: out-var, summary: "x_in, unless a fault says otherwise."}
modifiers:
  - {name: kind, type: string, default: none, summary: "none, init, hang_init, cycle, cycle_fatal, clear, clear_fail, nan, inf, overrun, hang, segv, abort or exit (see fault.c)."}
  - {name: at_cycle, type: int32, default: 0, min: 0, max: 1000000000, summary: "The task's Cycle (0: its first) at which a Cycle fault starts."}
  - {name: times, type: int32, default: 1, min: 0, max: 1000000000, summary: "How many Cycles in a row the fault lasts (0: for ever)."}
  - {name: elem, type: int32, default: 0, min: 0, max: 1023, summary: "nan, inf: the element of x_out written."}
  - {name: busy, type: double, default: 3, min: 0, max: 1000, summary: "overrun: the Cycle busy-waits this many task periods."}
  - {name: clear_after, type: int32, default: 0, min: 0, max: 1000000, summary: "clear: Clear fails this many times, then passes."}
  - {name: recover, type: bool, default: false, summary: "nan, inf: Error puts x_in back on x_out and recovers."}
build:
  sources: [fault.c]
