# subsystem b reads v as int32, subsystem a writes it as double
# expect: E093 at 9:11
kind: application
name: e093_app
subsystems:
  - name: a
    icons:
      - job: e093_write
  - name: b
    icons:
      - job: e093_read
