kind: application
name: c085_tuned
subsystems:
  - name: s
    set: {pid.kp: 123}
    icons: [{job: home}]
