<robot name="humanoid_double_support" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="12" gruebler_mobility="6" net_freedom="6" idle="0" mobility="6" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="pelvis"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_hip_yaw_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_hip_roll_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_ankle_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="L_foot"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_hip_yaw_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_hip_roll_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_thigh"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_shank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_ankle_link"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="R_foot"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="L_sole" type="fixed"><parent link="ground"/><child link="L_foot"/><origin xyz="0 0.1 0" rpy="0 0 0"/></joint>
  <joint name="R_sole" type="fixed"><parent link="ground"/><child link="R_foot"/><origin xyz="0 -0.1 0" rpy="0 0 0"/></joint>
  <joint name="L_ankle_roll" type="revolute"><parent link="L_foot"/><child link="L_ankle_link"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R_ankle_roll" type="revolute"><parent link="R_foot"/><child link="R_ankle_link"/><origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="L_ankle_pitch" type="revolute"><parent link="L_ankle_link"/><child link="L_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R_ankle_pitch" type="revolute"><parent link="R_ankle_link"/><child link="R_shank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="L_knee" type="revolute"><parent link="L_shank"/><child link="L_thigh"/><origin xyz="0.04 0 0.4" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R_knee" type="revolute"><parent link="R_shank"/><child link="R_thigh"/><origin xyz="0.04 0 0.4" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="L_hip_pitch" type="revolute"><parent link="L_thigh"/><child link="L_hip_roll_link"/><origin xyz="-0.04 0 0.4" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R_hip_pitch" type="revolute"><parent link="R_thigh"/><child link="R_hip_roll_link"/><origin xyz="-0.04 0 0.4" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="L_hip_roll" type="revolute"><parent link="L_hip_roll_link"/><child link="L_hip_yaw_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R_hip_roll" type="revolute"><parent link="R_hip_roll_link"/><child link="R_hip_yaw_link"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="L_hip_yaw" type="revolute"><parent link="L_hip_yaw_link"/><child link="pelvis"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="R_hip_yaw" type="revolute"><predecessor link="pelvis"><origin xyz="0 -0.2 0" rpy="0 0 0"/></predecessor><successor link="R_hip_yaw_link"><origin xyz="0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
