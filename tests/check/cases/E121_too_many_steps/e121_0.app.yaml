# Each application uses the next one 11 times, so the first expands to 11^5 =
# 161051 steps, more than the limit of 100000.
# expect: E121 at 9:14
kind: application
name: e121_0
subsystems:
  - name: arm
    icons:
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
      - app: e121_1
