# yaml-language-server: $schema=../../schemas/application.schema.json
# The Franka Emika Panda (examples/robots/panda/) held still for a second in
# its "ready" pose: the shared hold job, with the robot chosen, the chain cut
# at the hand (its two fingers are held by the robot interface, not driven:
# NDOF = 7) and the start pose q0 (the Panda's zero pose has joint 4 at 0,
# outside its limits [-3.0718, -0.0698]: see examples/robots/panda/README.md).
kind: application
name: hold_panda
summary: Hold the Panda still in its ready pose.
subsystems:
  - name: arm
    set:
      robot.model: ../robots/panda/panda.urdf
      robot.tip: fer_hand
      robot.q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
    icons:
      - job: hold
      - {object: duration, value: 1.0}
