? [a, b]
: c
kind: job
