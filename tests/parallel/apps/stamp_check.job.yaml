kind: job
name: stamp_check
summary: Reads the stamp vector from the other subsystem every cycle and counts torn reads.
external: [stamp]
tasks:
  - {task: checker, module: stamp_checker}
post: {until: checked >= 20000, timeout: 300}
