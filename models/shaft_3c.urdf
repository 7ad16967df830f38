<robot name="shaft_3c" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="6" gruebler_mobility="-6" net_freedom="2" idle="0" mobility="2" redundant_constraints="8" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shaft"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="bearing0__0"/>
  <joint name="bearing0_r0" type="revolute"><parent link="ground"/><child link="bearing0__0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="bearing0_p1" type="prismatic"><parent link="bearing0__0"/><child link="shaft"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="bearing1" type="cylindrical"><predecessor link="ground"><origin xyz="1.0 0 0" rpy="0 0 0"/></predecessor><successor link="shaft"><origin xyz="1.0 0 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
  <loop name="bearing2" type="cylindrical"><predecessor link="ground"><origin xyz="2.0 0 0" rpy="0 0 0"/></predecessor><successor link="shaft"><origin xyz="2.0 0 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
</robot>
