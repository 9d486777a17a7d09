# yaml-language-server: $schema=../../schemas/job.schema.json
# The world of two arms, stepped by one task until the arms are done.
kind: job
name: world
summary: Step the two-arm world; serves the arms' subsystems.
external: [tau_left, tau_right]
tasks:
  - task: world
    module: world_mujoco
    set: {model: ../scenes/two_arms.xml}
post:
  until: never      # a service: it ends when the arms' subsystems are done
  timeout: 600      # a watchdog
