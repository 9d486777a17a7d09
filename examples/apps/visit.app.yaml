# yaml-language-server: $schema=../../schemas/application.schema.json
# An incomplete application: move_to has no object, so the application has a
# gap of type joint_position. It cannot be built, but it can be used as an
# icon that requires a joint_position (see patrol.app.yaml).
kind: application
name: visit
summary: Move to a joint position (the gap) and stay there for a second.
subsystems:
  - name: arm
    icons:
      - job: move_to
      - job: hold
      - {object: duration, value: 1.0}
