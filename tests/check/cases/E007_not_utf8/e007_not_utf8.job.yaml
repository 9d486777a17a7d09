# the summary holds the byte 0xe9 (Latin-1 e-acute), which is not UTF-8
# expect: E007 at 5:13
kind: job
name: e007_not_utf8
summary: Café at noon.
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
