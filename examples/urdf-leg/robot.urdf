<?xml version="1.0"?>
<!-- A small quadruped's front-left leg, written for this example (same licence as leg-codegen).
     As in most robots' URDFs, the heavy parts hang off fixed joints: each drive's housing and
     the foot are links of their own, and the importer merges them into the body that moves. -->
<robot name="mini_quadruped">
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.09"/>
    </inertial>
  </link>

  <joint name="fl_hip_abduction" type="revolute">
    <parent link="trunk"/>
    <child link="fl_hip"/>
    <origin xyz="0.2 0.06 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="20" velocity="20"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <link name="fl_hip">
    <inertial>
      <origin xyz="0 0.03 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/>
    </inertial>
  </link>
  <joint name="fl_hip_housing_mount" type="fixed">
    <parent link="fl_hip"/>
    <child link="fl_hip_housing"/>
    <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="fl_hip_housing">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0.3"/>
      <mass value="0.6"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0006" iyz="0" izz="0.0004"/>
    </inertial>
  </link>

  <joint name="fl_hip_flexion" type="revolute">
    <parent link="fl_hip"/>
    <child link="fl_thigh"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="20"/>
  </joint>
  <link name="fl_thigh">
    <inertial>
      <origin xyz="0 0 -0.08"/>
      <mass value="0.9"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0002" iyy="0.004" iyz="0" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="fl_knee_housing_mount" type="fixed">
    <parent link="fl_thigh"/>
    <child link="fl_knee_housing"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="fl_knee_housing">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <joint name="fl_knee" type="revolute">
    <parent link="fl_thigh"/>
    <child link="fl_shank"/>
    <origin xyz="0 0 -0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="-0.1" effort="20" velocity="20"/>
  </joint>
  <link name="fl_shank">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.15"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.00004"/>
    </inertial>
  </link>
  <joint name="fl_ankle" type="fixed">
    <parent link="fl_shank"/>
    <child link="fl_foot"/>
    <origin xyz="0 0 -0.22"/>
  </joint>
  <link name="fl_foot">
    <inertial>
      <origin xyz="0 0 -0.02"/>
      <mass value="0.05"/>
      <inertia ixx="8e-6" ixy="0" ixz="0" iyy="8e-6" iyz="0" izz="8e-6"/>
    </inertial>
  </link>
</robot>
