# the post-condition compares 'e072_vec', of shape [3], with a number
# expect: E072 at 12:10
kind: job
name: e072_not_scalar
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: err
    module: e072_err
post:
  until: e072_vec < 0.1
  timeout: 5
