kind: 42
name: x
