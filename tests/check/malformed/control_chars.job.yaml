kind: job
name: "a\x1b[31mred"
tasks: [{task: a, module: b}]
post: {until: "\u0007", timeout: 1}
