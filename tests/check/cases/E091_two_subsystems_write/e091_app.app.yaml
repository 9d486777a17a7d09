# both subsystems write v (the done flags are renamed apart, v is not)
# expect: E091 at 10:11
kind: application
name: e091_app
subsystems:
  - name: left
    rename: {e091_done: done_left}
    icons:
      - job: e091_job
  - name: right
    rename: {e091_done: done_right}
    icons:
      - job: e091_job
