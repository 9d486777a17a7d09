# v is read from another subsystem, but no other subsystem writes it (fine inside a larger application)
# expect: W002 at 6:11
kind: application
name: w002_app
subsystems:
  - name: reader
    icons:
      - job: w002_read
