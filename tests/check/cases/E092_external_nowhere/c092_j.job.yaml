kind: job
name: c092_j
external: [v]
tasks: [{task: r, module: c092_r}]
post: {until: c092_done, timeout: 1}
