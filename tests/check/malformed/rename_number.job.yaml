kind: job
name: rename_number
tasks: [{task: a, module: robot_mujoco, rename: {q: 1}}]
post: {until: d, timeout: 1}
