<robot name="rssp" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="8" gruebler_mobility="2" net_freedom="2" idle="1" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="coupler"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="R" type="revolute"><parent link="ground"/><child link="crank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P" type="prismatic"><parent link="ground"/><child link="slider"/><origin xyz="3.323618303352553 0.4 0.9" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S1__0"/>
  <joint name="S1_rx" type="revolute"><parent link="crank"/><child link="S1__0"/><origin xyz="0.5 0.8660254037844386 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S1__1"/>
  <joint name="S1_ry" type="revolute"><parent link="S1__0"/><child link="S1__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="S1_rz" type="revolute"><parent link="S1__1"/><child link="coupler"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="S2" type="spherical"><predecessor link="coupler"><origin xyz="2.823618303352553 -0.4660254037844386 0.9" rpy="0 0 0"/></predecessor><successor link="slider"><origin xyz="0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
