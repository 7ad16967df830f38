<?xml version="1.0"?>
<!-- URDF+ equivalent of knee_connect.xml. -->
<robot name="knee_connect">
  <link name="ground"/>
  <link name="thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shin"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tarsus"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="achilles_rod"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hip_pitch" type="revolute" independent="true"><parent link="ground"/><child link="thigh"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="knee" type="revolute" independent="true"><parent link="thigh"/><child link="shin"/><origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="ankle" type="revolute"><parent link="shin"/><child link="tarsus"/><origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="rod_free" type="floating"><parent link="ground"/><child link="achilles_rod"/><origin xyz="0.08 0 -0.05"/></joint>
  <loop name="rod_top" type="spherical"><predecessor link="achilles_rod"/><successor link="thigh"/></loop>
  <loop name="rod_heel" type="spherical"><predecessor link="achilles_rod"><origin xyz="-0.14 0 -0.91"/></predecessor><successor link="tarsus"/></loop>
</robot>
