# an icon has an extra key 'jobs' next to 'job'
# expect: E003 at 8:21
kind: application
name: e003_unknown_icon_key
subsystems:
  - name: arm
    icons:
      - {job: home, jobs: home}
