<robot name="quadruped_point_feet" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="3" gross_freedom="24" gruebler_mobility="6" net_freedom="6" idle="0" mobility="6" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="trunk"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FL_hip"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FL_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FL_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FR_hip"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FR_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FR_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HL_hip"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HL_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HL_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HR_hip"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HR_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="HR_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="FL_foot__0"/>
  <joint name="FL_foot_rx" type="revolute"><parent link="ground"/><child link="FL_foot__0"/><origin xyz="0.38 0.25 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="FL_foot__1"/>
  <joint name="FL_foot_ry" type="revolute"><parent link="FL_foot__0"/><child link="FL_foot__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FL_foot_rz" type="revolute"><parent link="FL_foot__1"/><child link="FL_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="FR_foot__0"/>
  <joint name="FR_foot_rx" type="revolute"><parent link="ground"/><child link="FR_foot__0"/><origin xyz="0.38 -0.25 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="FR_foot__1"/>
  <joint name="FR_foot_ry" type="revolute"><parent link="FR_foot__0"/><child link="FR_foot__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FR_foot_rz" type="revolute"><parent link="FR_foot__1"/><child link="FR_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="HL_foot__0"/>
  <joint name="HL_foot_rx" type="revolute"><parent link="ground"/><child link="HL_foot__0"/><origin xyz="-0.42000000000000004 0.25 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="HL_foot__1"/>
  <joint name="HL_foot_ry" type="revolute"><parent link="HL_foot__0"/><child link="HL_foot__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HL_foot_rz" type="revolute"><parent link="HL_foot__1"/><child link="HL_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="HR_foot__0"/>
  <joint name="HR_foot_rx" type="revolute"><parent link="ground"/><child link="HR_foot__0"/><origin xyz="-0.42000000000000004 -0.25 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="HR_foot__1"/>
  <joint name="HR_foot_ry" type="revolute"><parent link="HR_foot__0"/><child link="HR_foot__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HR_foot_rz" type="revolute"><parent link="HR_foot__1"/><child link="HR_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FL_KFE" type="revolute"><parent link="FL_shank"/><child link="FL_thigh"/><origin xyz="0.10000000000000003 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FR_KFE" type="revolute"><parent link="FR_shank"/><child link="FR_thigh"/><origin xyz="0.10000000000000003 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HL_KFE" type="revolute"><parent link="HL_shank"/><child link="HL_thigh"/><origin xyz="0.10000000000000003 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HR_KFE" type="revolute"><parent link="HR_shank"/><child link="HR_thigh"/><origin xyz="0.10000000000000003 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FL_HFE" type="revolute"><parent link="FL_thigh"/><child link="FL_hip"/><origin xyz="-0.08000000000000002 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FR_HFE" type="revolute"><parent link="FR_thigh"/><child link="FR_hip"/><origin xyz="-0.08000000000000002 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HL_HFE" type="revolute"><parent link="HL_thigh"/><child link="HL_hip"/><origin xyz="-0.08000000000000002 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="HR_HFE" type="revolute"><parent link="HR_thigh"/><child link="HR_hip"/><origin xyz="-0.08000000000000002 0 0.25" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="FL_HAA" type="revolute"><parent link="FL_hip"/><child link="trunk"/><origin xyz="0 -0.04999999999999999 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="FR_HAA" type="revolute"><predecessor link="trunk"><origin xyz="0 -0.4 0" rpy="0 0 0"/></predecessor><successor link="FR_hip"><origin xyz="0 0.04999999999999999 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
  <loop name="HL_HAA" type="revolute"><predecessor link="trunk"><origin xyz="-0.8 0 0" rpy="0 0 0"/></predecessor><successor link="HL_hip"><origin xyz="0 -0.04999999999999999 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
  <loop name="HR_HAA" type="revolute"><predecessor link="trunk"><origin xyz="-0.8 -0.4 0" rpy="0 0 0"/></predecessor><successor link="HR_hip"><origin xyz="0 0.04999999999999999 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
</robot>
