# onika.lock with a commit that is not 40 hex digits (edited by hand)
# expect: E186 at onika.lock:7:13
kind: project
search: []
libraries:
  - {name: far, url: "https://example.invalid/far.git", revision: main}
