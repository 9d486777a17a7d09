# an object starts the subsystem, with no action before it
# expect: E061 at 8:18
kind: application
name: e061_start
subsystems:
  - name: arm
    icons:
      - {object: duration, value: 1.0}
      - job: home
