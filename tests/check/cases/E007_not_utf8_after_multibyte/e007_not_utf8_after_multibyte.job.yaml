# the byte 0xff (not UTF-8) follows two UTF-8 characters on its line (column in characters)
# expect: E007 at 5:18
kind: job
name: e007_not_utf8_after_multibyte
summary: déjà vu �
tasks:
  - {task: timer, module: timer, set: {duration: 1.0}}
post: {until: timer_done, timeout: 5}
