# the subsystem runs jobs at 333 Hz and 500 Hz: no common base tick at or below 10000 Hz
# expect: E051 at 6:11
kind: application
name: e051s_subsystem
subsystems:
  - name: arm
    icons:
      - job: e051s_slow
      - job: e051s_fast
