kind: job
name: huge_float
tasks: [{task: a, module: robot_mujoco, frequency: 1e400}]
post: {until: d, timeout: 1}
