<robot name="watt_six_bar" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="7" gruebler_mobility="-5" net_freedom="1" idle="0" mobility="1" redundant_constraints="6" singular="false"/>
  <mechscrew:expect lambda="3" loops="2" gross_freedom="7" gruebler_mobility="1" net_freedom="1" idle="0" mobility="1" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l5"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="A0" type="revolute"><parent link="ground"/><child link="l1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="B0" type="revolute"><parent link="ground"/><child link="l3"/><origin xyz="4.0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1.0 1.0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="D" type="revolute"><parent link="l3"/><child link="l5"/><origin xyz="1.0 2.0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="C" type="revolute"><parent link="l2"/><child link="l4"/><origin xyz="1.0 2.0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="B" type="revolute"><predecessor link="l2"><origin xyz="2.0 0.5 0" rpy="0 0 0"/></predecessor><successor link="l3"><origin xyz="-1.0 1.5 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="E" type="revolute"><predecessor link="l4"><origin xyz="2.0 0.5 0" rpy="0 0 0"/></predecessor><successor link="l5"><origin xyz="-1.0 1.5 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
