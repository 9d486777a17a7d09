# an object icon names the type 'e010_notype', which no type file defines
# expect: E010 at 9:18
kind: application
name: e010_unknown_object_type
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: e010_notype, value: 1.0}
