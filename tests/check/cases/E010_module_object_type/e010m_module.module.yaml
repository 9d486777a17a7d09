# a modifier is filled by an object of type 'e010m_notype', which no type file defines
# expect: E010 at 11:26
kind: module
name: e010m_module
summary: A module whose modifier names an unknown object type.
timing: periodic
frequency: 100
ports:
  - {var: e010m_out, type: double, mode: out-var}
modifiers:
  - {name: goal, object: e010m_notype}
