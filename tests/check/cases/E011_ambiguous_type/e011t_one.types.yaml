kind: types
types:
  - {name: e011t_wait, element: double, min: 0}
