# job 'e008_right' is in a file named e008_wrong.job.yaml
# expect: E008 at 4:7
kind: job
name: e008_right
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
