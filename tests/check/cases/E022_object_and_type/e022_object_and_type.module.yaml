# modifier 'wait' is filled by an object and also has a type
# expect: E022 at 11:12
kind: module
name: e022_object_and_type
summary: A module with one badly declared modifier.
timing: periodic
frequency: 100
ports:
  - {var: e022_object_and_type_out, type: double, mode: out-var}
modifiers:
  - {name: wait, object: duration, type: double}
