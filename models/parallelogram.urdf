<robot name="parallelogram" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="4" gruebler_mobility="-2" net_freedom="1" idle="0" mobility="1" redundant_constraints="3" singular="false"/>
  <mechscrew:expect lambda="3" loops="1" gross_freedom="4" gruebler_mobility="1" net_freedom="1" idle="0" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="coupler"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rocker"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="O" type="revolute"><parent link="ground"/><child link="crank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="D" type="revolute"><parent link="ground"/><child link="rocker"/><origin xyz="3.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A" type="revolute"><parent link="crank"/><child link="coupler"/><origin xyz="0.5 0.8660254037844386 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="B" type="revolute"><predecessor link="coupler"><origin xyz="3.0 0 0" rpy="0 0 0"/></predecessor><successor link="rocker"><origin xyz="0.5 0.8660254037844386 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
