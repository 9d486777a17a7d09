# yaml-language-server: $schema=../schemas/types.schema.json
# The object types that applications may carry (the seed's preference file).
kind: types
summary: Object types of the standard module library.
types:
  - name: joint_position
    summary: A configuration of the arm, one angle per joint.
    element: double
    shape: NDOF
    unit: rad
    min: -6.2832
    max: 6.2832
  - name: cartesian_point
    summary: A point in the world frame.
    element: double
    shape: 3
    unit: m
  - name: duration
    summary: A length of time.
    element: double
    unit: s
    min: 0
    max: 86400
