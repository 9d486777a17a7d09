kind: application
name: value_mapping
subsystems:
  - name: s
    icons: [{job: move_to}, {object: joint_position, value: {a: b}}, null, 3, [x]]
