# a port whose value the model gives, but no modifier names the model (no 'format')
# expect: E161 at 9:61
kind: module
name: e161_count
summary: A robot interface that says its joint count comes from a model it never names.
timing: periodic
frequency: 100
ports:
  - {var: e161_n, type: int32, mode: out-const, from_model: joint_count}
modifiers:
  - {name: model, type: path, default: e161_count.module.yaml}
