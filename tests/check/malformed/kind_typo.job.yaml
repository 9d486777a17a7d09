kind: jbo
name: x
