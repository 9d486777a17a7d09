# a rename connects a reader in mm to a writer in m: the warning is at the rename
# expect: W003 at 10:24
kind: job
name: w003r_units
tasks:
  - task: src
    module: w003r_src
  - task: dst
    module: w003r_dst
    rename: {w003r_mm: w003r_length}
  - task: timer
    module: timer
    set: {duration: 1.0}
post: {until: timer_done, timeout: 5}
