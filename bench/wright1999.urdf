<?xml version="1.0"?>
<!-- The leg of specs/wright1999.yaml for dynibo (benchmark peer). The root link is the body
     frame (x forward, y right, z down); the benchmark rolls it by π about x so that URDF's
     gravity (world −z) acts along the body's +z. Joint 1's frame has the columns e11, e12, e13
     of eq 13 (a −90° pitch); joints 2-4 turn about their z axes as in eq 15. Centres of mass on
     the link axes, inertias diagonal in the link frames: the values of the spec, checked by
     tests/urdf.rs against the reference. -->
<robot name="wright1999">
  <link name="body"/>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="body"/><child link="link1"/>
    <origin xyz="0.25 0.15 0.05" rpy="0 -1.5707963267948966 0"/>
    <axis xyz="1 0 0"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="100"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.04 0 0"/><mass value="0.6"/>
      <inertia ixx="0.0003" iyy="0.0004" izz="0.00045" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="100"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/>
      <inertia ixx="0.0004" iyy="0.0112" izz="0.0114" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="knee" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="100"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.14 0 0"/><mass value="0.9"/>
      <inertia ixx="0.0002" iyy="0.0068" izz="0.0069" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="ankle" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="100"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>
      <inertia ixx="0.00002" iyy="0.00017" izz="0.00018" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
