kind: job
name: x