kind: job
name: tasks_numbers
tasks: [1, 2, null]
post: {until: d, timeout: 1}
