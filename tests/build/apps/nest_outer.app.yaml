# Level 1: nest_middle is an action requiring a joint_position; then a visit of its own.
kind: application
name: nest_outer
subsystems:
  - name: arm
    icons:
      - app: nest_middle
      - {object: joint_position, value: [0.4, -0.3, 0.5]}
      - app: nest_inner
      - {object: joint_position, value: [-0.2, 0.2, -0.2]}
      - job: home
