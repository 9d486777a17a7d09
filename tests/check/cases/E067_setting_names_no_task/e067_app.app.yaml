# the subsystem sets a modifier of a task that none of its jobs has
# expect: E067 at 7:11
kind: application
name: e067_app
subsystems:
  - name: arm
    set: {robo.model: ../../../../examples/robots/arm3.urdf}
    icons:
      - job: home
