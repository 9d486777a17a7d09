# the subsystem renames a variable that none of its jobs uses
# expect: E094 at 7:14
kind: application
name: e094_app
subsystems:
  - name: arm
    rename: {qq: q_left}
    icons:
      - job: home
