<?xml version="1.0"?>
<!-- an SDF file, not a URDF -->
<!-- expect: E150 at 4:1 -->
<sdf version="1.6">
  <model name="t"/>
</sdf>
