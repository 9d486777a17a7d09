# application 'e066_self' uses itself as an icon
# expect: E066 at 9:14
kind: application
name: e066_self
subsystems:
  - name: arm
    icons:
      - job: home
      - app: e066_self
