# the duration object's value is a string, not a double
# expect: E063 at 9:35
kind: application
name: e063_element_type
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: duration, value: long}
