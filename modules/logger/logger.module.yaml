# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: logger
summary: Writes the joint positions, references and torques to a run log (the CSV and metadata file of the program's --log).
timing: periodic
frequency: 100
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: tau, type: double, shape: NDOF, mode: in-var, unit: N*m}
modifiers:
  - {name: file, type: string, default: arm_log.csv, summary: "The CSV file to write (its metadata goes to FILE.json)."}
resources:
  - {name: log_file, summary: "The CSV file and its metadata file, which it writes from the start."}
build:
  sources: [logger.c]
