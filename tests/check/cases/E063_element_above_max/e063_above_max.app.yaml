# an element of the joint_position object is above the type's max 6.2832
# expect: E063 at 9:41
kind: application
name: e063_above_max
subsystems:
  - name: arm
    icons:
      - job: move_to
      - {object: joint_position, value: [0.1, 7.0, 0.0]}
