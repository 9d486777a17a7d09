kind: application
name: pc
summary: compound post-conditions, one after another
subsystems:
  - name: arm
    icons:
      - job: pc_or
      - job: pc_and
      - job: pc_not
