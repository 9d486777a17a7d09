# the post-condition compares the double 'e072_err' with true
# expect: E072 at 12:10
kind: job
name: e072_number_true
tasks:
  - task: timer
    module: timer
    set: {duration: 1.0}
  - task: err
    module: e072_err
post:
  until: e072_err == true
  timeout: 5
