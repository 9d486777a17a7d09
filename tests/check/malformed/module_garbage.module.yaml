kind: module
name: module_garbage
summary: 3
timing: sometimes
ports: [{var: 1, type: quaternion, mode: sideways, shape: -4}, {}]
modifiers: [{name: k, type: double, default: [1, x]}, {name: m, object: nope, default: 3}]
build: {sources: ["../../etc/passwd; rm -rf /"]}
