thigh
shank
<robot name="leg">
<link name="base"/>
<link name="thigh"><inertial><origin xyz="0 0 -0.1" rpy="0 0.1 0"/><mass value="1"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
<link name="shank"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<link name="foot"/>
<link name="toe"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
<joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><origin xyz="0 0.1 0" rpy="0 0 1.57079632679"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/><dynamics damping="0.1" friction="0.2"/></joint>
<joint name="knee" type="continuous"><parent link="thigh"/><child link="shank"/><origin xyz="0 0 -0.3"/><axis xyz="0 0.6 0.8"/></joint>
<joint name="ankle" type="fixed"><parent link="shank"/><child link="foot"/><origin xyz="0 0 -0.3" rpy="0.1 0 0"/></joint>
<joint name="toe_joint" type="prismatic"><parent link="shank"/><child link="toe"/><axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
<transmission name="t"/>
</robot>
