# yaml-language-server: $schema=../../schemas/application.schema.json
# Visit three Cartesian points with the hand of the Franka Emika Panda
# (examples/robots/panda/).  The only difference from reach_arm3.app.yaml and
# reach_arm6.app.yaml is the robot chosen in the subsystem's set: block: the
# model, the chain cut at the hand (its fingers held by the robot interface)
# and the start pose q0 (the Panda's zero pose is outside joint 4's limits).
kind: application
name: reach_panda
summary: Move the tool point to three Cartesian points in turn.
subsystems:
  - name: arm
    set:
      robot.model: ../robots/panda/panda.urdf
      robot.tip: fer_hand
      robot.q0: [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
    icons:
      - job: reach
      - {object: cartesian_point, value: [0.35, 0.1, 0.45]}
      - job: reach
      - {object: cartesian_point, value: [0.25, -0.25, 0.35]}
      - job: reach
      - {object: cartesian_point, value: [0.3, 0.3, 0.5]}
