kind: [job]
