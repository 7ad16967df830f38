<robot name="tsai_3upu_base_plane" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="15" gruebler_mobility="3" net_freedom="4" idle="0" mobility="4" redundant_constraints="1" singular="true" generic_net_freedom="3" generic_redundant_constraints="0"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="UA0__0"/>
  <joint name="UA0_r0" type="revolute"><parent link="ground"/><child link="UA0__0"/><origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="UA0_r1" type="revolute"><parent link="UA0__0"/><child link="lower0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="UA1__0"/>
  <joint name="UA1_r0" type="revolute"><parent link="ground"/><child link="UA1__0"/><origin xyz="-0.4999999999999998 0.8660254037844387 0" rpy="0 0 0"/><axis xyz="-0.8660254037844388 -0.49999999999999983 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="UA1_r1" type="revolute"><parent link="UA1__0"/><child link="lower1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="UA2__0"/>
  <joint name="UA2_r0" type="revolute"><parent link="ground"/><child link="UA2__0"/><origin xyz="-0.5000000000000004 -0.8660254037844384 0" rpy="0 0 0"/><axis xyz="0.8660254037844384 -0.5000000000000004 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="UA2_r1" type="revolute"><parent link="UA2__0"/><child link="lower2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 -1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P0" type="prismatic"><parent link="lower0"/><child link="upper0"/><origin xyz="-0.25 0 0" rpy="0 0 0"/><axis xyz="-1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P1" type="prismatic"><parent link="lower1"/><child link="upper1"/><origin xyz="0.12499999999999994 -0.2165063509461097 0" rpy="0 0 0"/><axis xyz="0.49999999999999983 -0.8660254037844388 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P2" type="prismatic"><parent link="lower2"/><child link="upper2"/><origin xyz="0.1250000000000001 0.2165063509461096 0" rpy="0 0 0"/><axis xyz="0.5000000000000004 0.8660254037844384 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="UB0__0"/>
  <joint name="UB0_r0" type="revolute"><parent link="upper0"/><child link="UB0__0"/><origin xyz="-0.25 0 0" rpy="0 0 0"/><axis xyz="0 0 -1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="UB0_r1" type="revolute"><parent link="UB0__0"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="UB1" type="universal"><predecessor link="upper1"><origin xyz="0.12499999999999994 -0.21650635094610965 0" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.7499999999999999 0.43301270189221935 0" rpy="0 0 0"/></successor><axis xyz="0 0 -1.0"/><axis2 xyz="-0.8660254037844388 -0.49999999999999983 0"/></loop>
  <loop name="UB2" type="universal"><predecessor link="upper2"><origin xyz="0.1250000000000001 0.2165063509461096 0" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.7500000000000002 -0.4330127018922192 0" rpy="0 0 0"/></successor><axis xyz="0 0 -1.0"/><axis2 xyz="0.8660254037844384 -0.5000000000000004 0"/></loop>
</robot>
