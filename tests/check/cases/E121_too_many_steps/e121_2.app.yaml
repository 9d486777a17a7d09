kind: application
name: e121_2
subsystems:
  - name: arm
    icons:
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
      - app: e121_3
