# an icon has both 'job' and 'value' (an icon is a job, an app or an object)
# expect: E005 at 8:9
kind: application
name: e005_icon_form
subsystems:
  - name: arm
    icons:
      - {job: home, value: 1.0}
