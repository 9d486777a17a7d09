<?xml version="1.0"?>
<!-- a 2-joint arm with fixed branches (a camera on its base, a sensor frame and a gripper on its flange):
     accepted without a tip, its chain the only one with moving joints, ending at the flange -->
<robot name="t">
  <link name="base"/>
  <joint name="camera_joint" type="fixed">
    <parent link="base"/>
    <child link="camera"/>
    <origin xyz="0.5 0 0.5"/>
  </joint>
  <link name="camera"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="l1">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="l2">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="sensor_joint" type="fixed">
    <parent link="l2"/>
    <child link="ft_sensor"/>
    <origin xyz="0 0 0.2"/>
  </joint>
  <link name="ft_sensor"/>
  <joint name="gripper_joint" type="fixed">
    <parent link="l2"/>
    <child link="gripper"/>
    <origin xyz="0 0 0.25"/>
  </joint>
  <link name="gripper">
    <inertial><mass value="0.2"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
