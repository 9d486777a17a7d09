kind: job
name: tasks_string
tasks: hello
post: {until: d, timeout: 1}
