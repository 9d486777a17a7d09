kind: job
name: "x
