kind: job
name: stamp_write
summary: Writes the stamp vector every cycle, until the application ends.
tasks:
  - {task: writer, module: stamp_writer}
post: {until: never, timeout: 300}
