kind: job
name: {a: 1}
tasks: [{task: a, module: b}]
post: {until: d, timeout: 1}
