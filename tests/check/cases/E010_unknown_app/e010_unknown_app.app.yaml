# an icon names the application 'e010_noapp', which is not on the search path
# expect: E010 at 8:14
kind: application
name: e010_unknown_app
subsystems:
  - name: arm
    icons:
      - app: e010_noapp
      - job: home
