# x is declared external (written by another subsystem), but a task of this job writes it
# expect: E037 at 5:12
kind: job
name: e037_job
external: [x]
tasks:
  - {task: w, module: e037_w}
post: {until: e037_done, timeout: 1}
