<robot name="kinematic_coupling_parallel_vees" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="5" gross_freedom="30" gruebler_mobility="0" net_freedom="1" idle="0" mobility="1" redundant_constraints="1" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="vee0l__0"/>
  <joint name="vee0l_p0" type="prismatic"><parent link="ground"/><child link="vee0l__0"/><origin xyz="1.0 -0.07071067811865477 -0.07071067811865477" rpy="0 0 0"/><axis xyz="0 0.7071067811865476 -0.7071067811865476"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="vee0l__1"/>
  <joint name="vee0l_p1" type="prismatic"><parent link="vee0l__0"/><child link="vee0l__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-1.0000000000000002 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="vee0l__2"/>
  <joint name="vee0l_r2" type="revolute"><parent link="vee0l__1"/><child link="vee0l__2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="vee0l__3"/>
  <joint name="vee0l_r3" type="revolute"><parent link="vee0l__2"/><child link="vee0l__3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="vee0l_r4" type="revolute"><parent link="vee0l__3"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="vee0r" type="point_contact"><predecessor link="ground"><origin xyz="1.0 0.07071067811865477 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="0 0.14142135623730953 0" rpy="0 0 0"/></successor><axis xyz="0 -0.7071067811865476 0.7071067811865476"/></loop>
  <loop name="vee1l" type="point_contact"><predecessor link="ground"><origin xyz="-0.4999999999999998 0.795314725665784 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.4999999999999998 0.8660254037844387 0" rpy="0 0 0"/></successor><axis xyz="0 0.7071067811865476 0.7071067811865476"/></loop>
  <loop name="vee1r" type="point_contact"><predecessor link="ground"><origin xyz="-0.4999999999999998 0.9367360819030934 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.4999999999999998 1.0074467600217483 0" rpy="0 0 0"/></successor><axis xyz="0 -0.7071067811865476 0.7071067811865476"/></loop>
  <loop name="vee2l" type="point_contact"><predecessor link="ground"><origin xyz="-0.5000000000000004 -0.9367360819030931 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.5000000000000004 -0.8660254037844384 0" rpy="0 0 0"/></successor><axis xyz="0 0.7071067811865476 0.7071067811865476"/></loop>
  <loop name="vee2r" type="point_contact"><predecessor link="ground"><origin xyz="-0.5000000000000004 -0.7953147256657837 -0.07071067811865477" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-1.5000000000000004 -0.7246040475471289 0" rpy="0 0 0"/></successor><axis xyz="0 -0.7071067811865476 0.7071067811865476"/></loop>
</robot>
