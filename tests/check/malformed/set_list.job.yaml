kind: job
name: set_list
tasks: [{task: a, module: robot_mujoco, set: [1, 2]}]
post: {until: d, timeout: 1}
