# Two subsystems on their own threads share a 64-element vector through the
# table: one writes all elements equal every cycle, the other checks that it
# never sees them unequal (a torn read).
kind: application
name: torn
subsystems:
  - name: writer
    service: true
    icons: [{job: stamp_write}]
  - name: reader
    icons: [{job: stamp_check}]
