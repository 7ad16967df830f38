<robot name="hooke_skew" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="4" gruebler_mobility="-2" net_freedom="1" idle="0" mobility="1" redundant_constraints="3" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="yoke1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="yoke2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="Ra" type="revolute"><parent link="ground"/><child link="yoke1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="Rb" type="revolute"><parent link="ground"/><child link="yoke2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.8660254037844387 0.49999999999999994 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="U" type="universal"><predecessor link="yoke1"><origin xyz="0 0 0" rpy="0 0 0"/></predecessor><successor link="yoke2"><origin xyz="0 0 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/><axis2 xyz="-0.4829629131445341 0.8365163037378079 0.25881904510252074"/></loop>
</robot>
