<robot name="shaft_2r" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="2" gruebler_mobility="-4" net_freedom="1" idle="0" mobility="1" redundant_constraints="5" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shaft"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="bearing0" type="revolute"><parent link="ground"/><child link="shaft"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="bearing1" type="revolute"><predecessor link="ground"><origin xyz="1.0 0 0" rpy="0 0 0"/></predecessor><successor link="shaft"><origin xyz="1.0 0 0" rpy="0 0 0"/></successor><axis xyz="1.0 0 0"/></loop>
</robot>
