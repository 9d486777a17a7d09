# yaml-language-server: $schema=../../../../schemas/module.schema.json
# Benchmark-only module (tests/bench): ends a job after n cycles, for the
# job-switch benchmark.
kind: module
name: bench_count
summary: count_done becomes true at the n-th cycle after On.
timing: periodic
frequency: 500
ports:
  - {var: count_done, type: bool, mode: out-var}
modifiers:
  - {name: n, type: int32, default: 5, min: 1, max: 1000000000}
build:
  sources: [bench_count.c]
