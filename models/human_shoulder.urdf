<robot name="human_shoulder" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="8" gruebler_mobility="2" net_freedom="2" idle="1" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upperarm"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="sleeve"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="forearm"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shoulder__0"/>
  <joint name="shoulder_rx" type="revolute"><parent link="ground"/><child link="shoulder__0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="shoulder__1"/>
  <joint name="shoulder_ry" type="revolute"><parent link="shoulder__0"/><child link="shoulder__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="shoulder_rz" type="revolute"><parent link="shoulder__1"/><child link="upperarm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="grip__0"/>
  <joint name="grip_rx" type="revolute"><parent link="ground"/><child link="grip__0"/><origin xyz="0 0.25 -0.19999999999999998" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="grip__1"/>
  <joint name="grip_ry" type="revolute"><parent link="grip__0"/><child link="grip__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="grip_rz" type="revolute"><parent link="grip__1"/><child link="forearm"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="humeral" type="revolute"><parent link="upperarm"/><child link="sleeve"/><origin xyz="0 0 -0.3" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="elbow" type="revolute"><predecessor link="sleeve"><origin xyz="0 0 0" rpy="0 0 0"/></predecessor><successor link="forearm"><origin xyz="0 -0.25 -0.1" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
</robot>
