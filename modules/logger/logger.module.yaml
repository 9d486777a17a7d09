# yaml-language-server: $schema=../../schemas/module.schema.json
kind: module
name: logger
summary: Writes the joint positions, references and torques to a CSV file.
timing: periodic
frequency: 100
ports:
  - {var: NDOF, type: int32, mode: in-const}
  - {var: q, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: q_ref, type: double, shape: NDOF, mode: in-var, unit: rad}
  - {var: tau, type: double, shape: NDOF, mode: in-var, unit: N*m}
modifiers:
  - {name: file, type: string, default: arm_log.csv, summary: The CSV file to write.}
resources:
  - {name: log_file, summary: The CSV file it appends to.}
build:
  sources: [logger.c]
