<robot name="five_bar" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="5" gruebler_mobility="-1" net_freedom="2" idle="0" mobility="2" redundant_constraints="3" singular="false"/>
  <mechscrew:expect lambda="3" loops="1" gross_freedom="5" gruebler_mobility="2" net_freedom="2" idle="0" mobility="2" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="O1" type="revolute"><parent link="ground"/><child link="l1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="O2" type="revolute"><parent link="ground"/><child link="l4"/><origin xyz="2.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="C1" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 1.2 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="C2" type="revolute"><parent link="l4"/><child link="l3"/><origin xyz="0.3999999999999999 1.0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="P" type="revolute"><predecessor link="l2"><origin xyz="0.8 1.0000000000000002 0" rpy="0 0 0"/></predecessor><successor link="l3"><origin xyz="-1.2999999999999998 1.2000000000000002 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
