# Level 2, incomplete: two nest_inner icons, neither followed by an object, so
# nest_middle has two gaps, both joint_position: one object fills them both.
kind: application
name: nest_middle
subsystems:
  - name: arm
    icons:
      - app: nest_inner
      - job: home
      - app: nest_inner
