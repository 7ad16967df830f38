<robot name="shaft_3s" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="9" gruebler_mobility="-3" net_freedom="1" idle="0" mobility="1" redundant_constraints="4" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shaft"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="bearing0__0"/>
  <joint name="bearing0_rx" type="revolute"><parent link="ground"/><child link="bearing0__0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="bearing0__1"/>
  <joint name="bearing0_ry" type="revolute"><parent link="bearing0__0"/><child link="bearing0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="bearing0_rz" type="revolute"><parent link="bearing0__1"/><child link="shaft"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="bearing1" type="spherical"><predecessor link="ground"><origin xyz="1.0 0 0" rpy="0 0 0"/></predecessor><successor link="shaft"><origin xyz="1.0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="bearing2" type="spherical"><predecessor link="ground"><origin xyz="2.0 0 0" rpy="0 0 0"/></predecessor><successor link="shaft"><origin xyz="2.0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
