# only a path modifier names a model file
# expect: E022 at 11:53
kind: module
name: e022_format
summary: A module whose model 'format' is on a string.
timing: periodic
frequency: 100
ports:
  - {var: e022_format_out, type: double, mode: out-var}
modifiers:
  - {name: model, type: string, default: x, format: urdf}
