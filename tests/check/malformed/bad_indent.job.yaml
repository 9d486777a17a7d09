kind: job
  name: x
 tasks: []
