<robot name="stool_point_feet" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="15" gruebler_mobility="3" net_freedom="3" idle="0" mobility="3" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="seat"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="foot0__0"/>
  <joint name="foot0_p0" type="prismatic"><parent link="ground"/><child link="foot0__0"/><origin xyz="3.061616997868383e-17 0.5 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__1"/>
  <joint name="foot0_p1" type="prismatic"><parent link="foot0__0"/><child link="foot0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__2"/>
  <joint name="foot0_r2" type="revolute"><parent link="foot0__1"/><child link="foot0__2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__3"/>
  <joint name="foot0_r3" type="revolute"><parent link="foot0__2"/><child link="foot0__3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="foot0_r4" type="revolute"><parent link="foot0__3"/><child link="seat"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="foot1" type="point_contact"><predecessor link="ground"><origin xyz="-0.4330127018922193 -0.25000000000000006 0" rpy="0 0 0"/></predecessor><successor link="seat"><origin xyz="-0.43301270189221935 -0.75 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="foot2" type="point_contact"><predecessor link="ground"><origin xyz="0.4330127018922192 -0.2500000000000002 0" rpy="0 0 0"/></predecessor><successor link="seat"><origin xyz="0.43301270189221913 -0.7500000000000002 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
