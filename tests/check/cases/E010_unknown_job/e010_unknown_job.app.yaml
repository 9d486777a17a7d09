# an icon names the job 'e010_nojob', which is not on the search path
# expect: E010 at 9:14
kind: application
name: e010_unknown_job
subsystems:
  - name: arm
    icons:
      - job: home
      - job: e010_nojob
