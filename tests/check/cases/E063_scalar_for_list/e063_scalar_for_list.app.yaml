# the joint_position object (a list of NDOF) is given a single number
# expect: E063 at 9:41
kind: application
name: e063_scalar_for_list
subsystems:
  - name: arm
    icons:
      - job: move_to
      - {object: joint_position, value: 0.5}
