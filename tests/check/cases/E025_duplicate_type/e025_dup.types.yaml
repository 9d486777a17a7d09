# the type file defines 'e025_gain' twice
# expect: E025 at 6:12
kind: types
types:
  - {name: e025_gain, element: double}
  - {name: e025_gain, element: double, min: 0}
