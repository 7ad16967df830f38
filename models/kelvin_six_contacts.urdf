<robot name="kelvin_six_contacts" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="5" gross_freedom="30" gruebler_mobility="0" net_freedom="0" idle="0" mobility="0" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="contact0__0"/>
  <joint name="contact0_p0" type="prismatic"><parent link="ground"/><child link="contact0__0"/><origin xyz="1.0707106781186548 0 -0.07071067811865477" rpy="0 0 0"/><axis xyz="-0.7071067811865476 0 -0.7071067811865476"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="contact0__1"/>
  <joint name="contact0_p1" type="prismatic"><parent link="contact0__0"/><child link="contact0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1.0000000000000002 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="contact0__2"/>
  <joint name="contact0_r2" type="revolute"><parent link="contact0__1"/><child link="contact0__2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="contact0__3"/>
  <joint name="contact0_r3" type="revolute"><parent link="contact0__2"/><child link="contact0__3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="contact0_r4" type="revolute"><parent link="contact0__3"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="contact1" type="point_contact"><predecessor link="ground"><origin xyz="0.9646446609406727 0.061237243569579464 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.10606601717798214 0.061237243569579464 0" rpy="0 0 0"/></successor><axis xyz="0.3535533905932736 -0.6123724356957946 0.7071067811865476"/></loop>
  <loop name="contact2" type="point_contact"><predecessor link="ground"><origin xyz="0.9646446609406726 -0.061237243569579436 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.10606601717798225 -0.061237243569579436 0" rpy="0 0 0"/></successor><axis xyz="0.3535533905932741 0.6123724356957944 0.7071067811865476"/></loop>
  <loop name="contact3" type="point_contact"><predecessor link="ground"><origin xyz="-0.5353553390593272 0.8047881602148592 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.606066017177982 0.8047881602148592 0" rpy="0 0 0"/></successor><axis xyz="0.35355339059327384 0.6123724356957946 0.7071067811865476"/></loop>
  <loop name="contact4" type="point_contact"><predecessor link="ground"><origin xyz="-0.4646446609406724 0.9272626473540182 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.5353553390593273 0.9272626473540182 0" rpy="0 0 0"/></successor><axis xyz="-0.35355339059327384 -0.6123724356957946 0.7071067811865476"/></loop>
  <loop name="contact5" type="point_contact"><predecessor link="ground"><origin xyz="-0.5000000000000004 -0.8660254037844384 -0.1" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.5707106781186553 -0.8660254037844384 -0.02928932188134524" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
