kind: job
name: café
