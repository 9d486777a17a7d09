kind: job
name: robôt
tasks: [{task: ä, module: 模块}]
post: {until: "ü < 1", timeout: 1}
