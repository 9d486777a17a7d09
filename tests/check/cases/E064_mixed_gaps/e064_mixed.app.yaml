# application 'e064_inner' has gaps of two types, so it cannot be used as an icon
# expect: E064 at 8:14
kind: application
name: e064_mixed
subsystems:
  - name: arm
    icons:
      - app: e064_inner
      - job: home
