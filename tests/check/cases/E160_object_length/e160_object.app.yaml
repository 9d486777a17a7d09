# move_to's robot is examples/robots/arm3.urdf: 3 joints, known at check time, so 2 values are too few
# onika-path: ../../../../examples
# expect: E160 at 10:41
kind: application
name: e160_object
subsystems:
  - name: arm
    icons:
      - job: move_to
      - {object: joint_position, value: [0.6, -0.4]}
