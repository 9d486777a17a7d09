# yaml-language-server: $schema=schemas/project.schema.json
# The project file: the folders searched for Onika documents (with their subfolders).
kind: project
search: [modules, examples]
