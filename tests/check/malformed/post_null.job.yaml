kind: job
name: post_null
tasks: [{task: a, module: robot_mujoco}]
post:
