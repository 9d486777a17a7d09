kind: job
name: c082_jb
external: [c1]
tasks: [{task: b, module: c082_b}]
post: {until: c082_bdone, timeout: 1}
