kind: job
name: post_garbage
tasks: [{task: a, module: joint_pid}]
post: {until: "q_err <<< 1; system(\"x\")", timeout: 1}
