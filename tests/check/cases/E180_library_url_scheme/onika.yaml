# a library whose URL is none of git's https://, ssh://, git:// or file:// (ext:: runs a program)
# expect: E180 at 6:22
kind: project
search: []
libraries:
  - {name: far, url: "ext::sh -c touch% /tmp/x", revision: main}
