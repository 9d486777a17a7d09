kind: module
name: c_log
summary: writes a file from its Init to its Kill
timing: periodic
frequency: 100
ports: []
modifiers:
  - {name: file, type: string, default: run.csv}
resources:
  - {name: log_file, summary: the file it writes}
