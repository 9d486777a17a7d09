kind: job
name: x
tasks:
	- task: a
