kind: project
search: 3
