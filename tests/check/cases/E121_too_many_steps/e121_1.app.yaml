kind: application
name: e121_1
subsystems:
  - name: arm
    icons:
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
      - app: e121_2
