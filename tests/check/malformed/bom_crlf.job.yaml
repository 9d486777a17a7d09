kind: job
name: bom_crlf
tasks: [{task: a, module: zzz}]
post: {until: d, timeout: 1}
