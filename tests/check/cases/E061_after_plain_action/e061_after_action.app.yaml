# an object follows job 'home', which requires no object
# expect: E061 at 9:18
kind: application
name: e061_after_action
subsystems:
  - name: arm
    icons:
      - job: home
      - {object: duration, value: 1.0}
