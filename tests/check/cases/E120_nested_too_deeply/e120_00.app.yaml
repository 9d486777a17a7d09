# A chain of 65 nested applications, one more than the limit; the other
# files here are its links.
# expect: E120 at 9:14
kind: application
name: e120_00
subsystems:
  - name: arm
    icons:
      - app: e120_01
