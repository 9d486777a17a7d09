<?xml version="1.0"?>
<!-- a malformed URDF for tests/faults: the link element is never closed -->
<robot name="broken">
  <link name="base"
</robot>
