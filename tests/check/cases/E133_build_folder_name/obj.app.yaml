# an application named 'obj': its program DIR/obj would be onika build's obj/ folder
# expect: E133 at 4:7
kind: application
name: obj
subsystems:
  - name: arm
    icons: [{job: home}]
