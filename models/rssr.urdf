<robot name="rssr" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="8" gruebler_mobility="2" net_freedom="2" idle="1" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="coupler"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rocker"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="R1" type="revolute"><parent link="ground"/><child link="crank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R2" type="revolute"><parent link="ground"/><child link="rocker"/><origin xyz="4.0 0 2.0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S1__0"/>
  <joint name="S1_rx" type="revolute"><parent link="crank"/><child link="S1__0"/><origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S1__1"/>
  <joint name="S1_ry" type="revolute"><parent link="S1__0"/><child link="S1__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="S1_rz" type="revolute"><parent link="S1__1"/><child link="coupler"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="S2" type="spherical"><predecessor link="coupler"><origin xyz="3.0 1.2 2.0" rpy="0 0 0"/></predecessor><successor link="rocker"><origin xyz="0 1.2 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
