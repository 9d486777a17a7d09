kind: job
name: c082_ja
external: [c2]
tasks: [{task: a, module: c082_a}]
post: {until: c082_adone, timeout: 1}
