# a path modifier cannot be live (a file is opened once, in Init)
# expect: E027 at 13:5
kind: module
name: e027_live_path
summary: A module that says it reads a file name in every cycle.
timing: periodic
frequency: 100
ports:
  - {var: e027_live_path_out, type: double, mode: out-var}
modifiers:
  - name: model
    type: path
    live: true
    default: e027_live_path.module.yaml
