# a library, and no onika.lock beside this file: onika fetch was not run
# expect: E181 at 6:5
kind: project
search: []
libraries:
  - {name: far, url: "https://example.invalid/far.git", revision: main}
