# object type 'e025_angle' has min 1 above max -1
# expect: E025 at 5:12
kind: types
types:
  - {name: e025_angle, element: double, min: 1, max: -1}
