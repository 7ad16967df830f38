<robot name="slider_crank_rsrc" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="7" gruebler_mobility="1" net_freedom="1" idle="0" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="O" type="revolute"><parent link="ground"/><child link="crank"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="P__0"/>
  <joint name="P_p0" type="prismatic"><parent link="ground"/><child link="P__0"/><origin xyz="3.3722813232690143 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P_r1" type="revolute"><parent link="P__0"/><child link="slider"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="A__0"/>
  <joint name="A_rx" type="revolute"><parent link="crank"/><child link="A__0"/><origin xyz="0.5 0.8660254037844386 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="A__1"/>
  <joint name="A_ry" type="revolute"><parent link="A__0"/><child link="A__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A_rz" type="revolute"><parent link="A__1"/><child link="rod"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="B" type="revolute"><predecessor link="rod"><origin xyz="2.8722813232690143 -0.8660254037844386 0" rpy="0 0 0"/></predecessor><successor link="slider"><origin xyz="0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
