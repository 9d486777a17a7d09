kind: job
kind: job
name: duplicate_keys
name: again
