# module 'e008m_other' is in a file named e008m_file.module.yaml
# expect: E008 at 4:7
kind: module
name: e008m_other
summary: A module whose file has another name.
timing: periodic
frequency: 100
ports:
  - {var: e008m_out, type: double, mode: out-var}
