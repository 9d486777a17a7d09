# a revision that git would read as an option
# expect: E180 at 8:15
kind: project
search: []
libraries:
  - name: far
    url: https://example.invalid/far.git
    revision: --upload-pack=touch
