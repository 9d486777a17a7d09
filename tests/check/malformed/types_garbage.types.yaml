kind: types
types: [{name: t, element: double, shape: 0}, {name: t, element: double, min: 5, max: 1}, 7]
