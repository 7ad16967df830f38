<robot name="bennett" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="1" gross_freedom="4" gruebler_mobility="-2" net_freedom="1" idle="0" mobility="1" redundant_constraints="3" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="R1" type="revolute"><parent link="ground"/><child link="l1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R4" type="revolute"><parent link="ground"/><child link="l3"/><origin xyz="-1.7320508075688772 4.163336342344337e-16 -5.551115123125783e-17" rpy="0 0 0"/><axis xyz="4.2945369407971275e-17 0.8660254037844386 0.5000000000000001"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5403023058681398 0.8414709848078965 0" rpy="0 0 0"/><axis xyz="0.4207354924039482 -0.2701511529340698 0.8660254037844387"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="R3" type="revolute"><predecessor link="l2"><origin xyz="-1.3492470429630719 -1.0337436965054692 0.33302610556923906" rpy="0 0 0"/></predecessor><successor link="l3"><origin xyz="0.9231060704739451 -0.19227271169757307 0.3330261055692391" rpy="0 0 0"/></successor><axis xyz="-0.1922727116975729 0.5192234823815137 0.8327293556012517"/></loop>
</robot>
