# two objects follow job 'hold', which takes one
# expect: E061 at 10:18
kind: application
name: e061_two_objects
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: duration, value: 1.0}
      - {object: duration, value: 2.0}
