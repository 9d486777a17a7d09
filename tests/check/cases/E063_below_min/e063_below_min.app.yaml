# the duration object is negative (the type's minimum is 0)
# expect: E063 at 9:35
kind: application
name: e063_below_min
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: duration, value: -1.0}
