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
  - name: cartesian_pose
    summary: >-
      A pose of the tool frame in the world frame, [x, y, z, roll, pitch, yaw]: the position
      (m), then the orientation as URDF's fixed-axis roll-pitch-yaw (rad), R = Rz(yaw) Ry(pitch)
      Rx(roll): roll about the world x axis, then pitch about y, then yaw about z. One unit per
      type: the unit below names both.
    element: double
    shape: 6
    unit: m, rad
  - name: duration
    summary: A length of time.
    element: double
    unit: s
    min: 0
    max: 86400
