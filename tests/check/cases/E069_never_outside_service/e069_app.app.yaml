# a job that never ends, in a subsystem that is not a service: the application could never end
# expect: E069 at 6:11
kind: application
name: e069_app
subsystems:
  - name: main
    icons:
      - job: e069_forever
