# two subsystems are named 'arm'
# expect: E068 at 9:11
kind: application
name: e068_dup_subsystem
subsystems:
  - name: arm
    icons:
      - job: home
  - name: arm
    icons:
      - job: home
