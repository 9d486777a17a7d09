kind: job
name: !!binary aGVsbG8=
