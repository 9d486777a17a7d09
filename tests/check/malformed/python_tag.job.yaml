kind: !!python/object:os.system job
name: x
