kind: job
name: c086_jw
tasks: [{task: w, module: c086_w}]
post: {until: c086_wdone, timeout: 1}
