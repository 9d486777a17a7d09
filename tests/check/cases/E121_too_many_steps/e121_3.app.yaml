kind: application
name: e121_3
subsystems:
  - name: arm
    icons:
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
      - app: e121_4
