base
foot
<robot name="leg">
  <link name="base"/>
  <link name="thigh"><inertial><mass value="1.0"/><origin xyz="0 0 -0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial></link>
  <link name="shank"><inertial><mass value="0.3"/><origin xyz="0 0 -0.1"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.0003"/></inertial></link>
  <link name="foot"/>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="20" velocity="10"/><dynamics damping="0.05" friction="0.3"/></joint>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shank"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/><limit lower="-2" upper="0" effort="20" velocity="10"/><dynamics damping="-0.1" friction="0.2"/></joint>
  <joint name="ankle" type="fixed"><parent link="shank"/><child link="foot"/><origin xyz="0 0 -0.2"/></joint>
</robot>
