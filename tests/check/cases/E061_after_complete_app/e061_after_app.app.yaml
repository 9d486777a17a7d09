# an object follows application 'tour', which is complete and requires no object
# expect: E061 at 9:18
kind: application
name: e061_after_app
subsystems:
  - name: arm
    icons:
      - app: tour
      - {object: duration, value: 1.0}
