<?xml version="1.0"?>
<!-- an element is not closed -->
<!-- the position is asserted by the job beside this file -->
<robot name="t">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="l1">
</robot>
