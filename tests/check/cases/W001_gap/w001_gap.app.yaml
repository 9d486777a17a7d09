# job 'hold' requires a duration object, and none follows it (a gap)
# expect: W001 at 9:14
kind: application
name: w001_gap
subsystems:
  - name: arm
    icons:
      - job: home
      - job: hold
