kind: application
name: c085_tuned
subsystems:
  - name: s
    set: {ctl.omega: 25}
    icons: [{job: home}]
