<robot name="kelvin_lumped" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="12" gruebler_mobility="0" net_freedom="0" idle="0" mobility="0" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="trihedral__0"/>
  <joint name="trihedral_rx" type="revolute"><parent link="ground"/><child link="trihedral__0"/><origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="trihedral__1"/>
  <joint name="trihedral_ry" type="revolute"><parent link="trihedral__0"/><child link="trihedral__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="trihedral_rz" type="revolute"><parent link="trihedral__1"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="vee" type="sphere_cylinder"><predecessor link="ground"><origin xyz="-0.4999999999999998 0.8660254037844387 0" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.4999999999999998 0.8660254037844387 0" rpy="0 0 0"/></successor><axis xyz="0.8660254037844386 -0.5000000000000001 0"/></loop>
  <loop name="flat" type="point_contact"><predecessor link="ground"><origin xyz="-0.5000000000000004 -0.8660254037844384 -0.1" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.5000000000000004 -0.8660254037844384 -0.1" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
