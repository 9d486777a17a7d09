kind: application
name: icons_null
subsystems: [{name: s, icons: [null]}, null, {name: 3}]
