<robot name="table_point_feet" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="3" gross_freedom="20" gruebler_mobility="2" net_freedom="3" idle="0" mobility="3" redundant_constraints="1" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="top"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="foot0__0"/>
  <joint name="foot0_p0" type="prismatic"><parent link="ground"/><child link="foot0__0"/><origin xyz="1.0 0.6 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__1"/>
  <joint name="foot0_p1" type="prismatic"><parent link="foot0__0"/><child link="foot0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__2"/>
  <joint name="foot0_r2" type="revolute"><parent link="foot0__1"/><child link="foot0__2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="foot0__3"/>
  <joint name="foot0_r3" type="revolute"><parent link="foot0__2"/><child link="foot0__3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="foot0_r4" type="revolute"><parent link="foot0__3"/><child link="top"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="foot1" type="point_contact"><predecessor link="ground"><origin xyz="1.0 -0.6 0" rpy="0 0 0"/></predecessor><successor link="top"><origin xyz="0 -1.2 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="foot2" type="point_contact"><predecessor link="ground"><origin xyz="-1.0 0.6 0" rpy="0 0 0"/></predecessor><successor link="top"><origin xyz="-2.0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="foot3" type="point_contact"><predecessor link="ground"><origin xyz="-1.0 -0.6 0" rpy="0 0 0"/></predecessor><successor link="top"><origin xyz="-2.0 -1.2 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
