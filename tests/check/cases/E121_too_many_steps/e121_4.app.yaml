kind: application
name: e121_4
subsystems:
  - name: arm
    icons:
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
      - app: e121_5
