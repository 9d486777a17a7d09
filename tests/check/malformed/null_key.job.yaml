~: 1
kind: job
