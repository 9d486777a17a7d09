# job 'hold' requires a duration, but a joint_position follows it
# expect: E062 at 9:18
kind: application
name: e062_wrong_type
subsystems:
  - name: arm
    icons:
      - job: hold
      - {object: joint_position, value: [0.0, 0.0, 0.0]}
