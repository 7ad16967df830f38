<?xml version="1.0"?>
<!-- A rigid table: a top and four legs welded to it. Contacts come from a sidecar file. -->
<robot name="table">
  <link name="top"><inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="leg_FL"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="leg_FR"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="leg_HL"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="leg_HR"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="FL" type="fixed"><parent link="top"/><child link="leg_FL"/><origin xyz="0.5 0.3 0"/></joint>
  <joint name="FR" type="fixed"><parent link="top"/><child link="leg_FR"/><origin xyz="0.5 -0.3 0"/></joint>
  <joint name="HL" type="fixed"><parent link="top"/><child link="leg_HL"/><origin xyz="-0.5 0.3 0"/></joint>
  <joint name="HR" type="fixed"><parent link="top"/><child link="leg_HR"/><origin xyz="-0.5 -0.3 0"/></joint>
</robot>
