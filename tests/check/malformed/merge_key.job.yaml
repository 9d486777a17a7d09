base: &b {task: a, module: robot_mujoco}
kind: job
name: merge_key
tasks: [{<<: *b}]
post: {until: d, timeout: 1}
