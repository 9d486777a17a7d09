kind: application
name: c083
subsystems:
  - name: s
    icons: [{app: c083_pair}]
# expect: E083 at 5:19
