# a locked library whose commit the cache does not hold (a fresh machine)
# expect: E182 at 6:5
kind: project
search: []
libraries:
  - {name: far, url: "https://example.invalid/far.git", revision: main}
