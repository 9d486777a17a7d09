# job 'e011j_dup' is defined in two folders of ONIKA_PATH (a/ and b/)
# expect: E011 at 9:14
# onika-path: a b
kind: application
name: e011j_ambiguous_job
subsystems:
  - name: arm
    icons:
      - job: e011j_dup
