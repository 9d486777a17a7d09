# object type 'e011t_wait' is defined by two type files
# expect: E011 at 9:18
kind: application
name: e011t_ambiguous_type
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: e011t_wait, value: 1.0}
