# yaml-language-server: $schema=../../schemas/application.schema.json
# Visit three Cartesian points with the tool of the arm3 robot.  The only
# difference between reach_arm3.app.yaml and reach_arm6.app.yaml is the
# robot chosen in the subsystem's set: block (and the application's name).
# The start pose q0 is bent: arm3's zero pose, straight up, is singular for
# the tool point (`onika robot examples/robots/arm3.urdf` says so), and a
# Cartesian move started there swings the yaw joint at its speed limit.
kind: application
name: reach_arm3
summary: Move the tool point to three Cartesian points in turn.
subsystems:
  - name: arm
    set: {robot.model: ../robots/arm3.urdf, robot.q0: [0, 0.3, 0.6]}
    icons:
      - job: reach
      - {object: cartesian_point, value: [0.35, 0.1, 0.45]}
      - job: reach
      - {object: cartesian_point, value: [0.25, -0.25, 0.35]}
      - job: reach
      - {object: cartesian_point, value: [0.3, 0.3, 0.5]}
