<robot name="gough_stewart_6ups" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="5" gross_freedom="36" gruebler_mobility="6" net_freedom="6" idle="0" mobility="6" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="lower5"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="upper5"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="U0__0"/>
  <joint name="U0_r0" type="revolute"><parent link="ground"/><child link="U0__0"/><origin xyz="0.984807753012208 0.17364817766693033 0" rpy="0 0 0"/><axis xyz="-0.43733424357123385 -0.8992990378066557 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U0_r1" type="revolute"><parent link="U0__0"/><child link="lower0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.7924450588410962 -0.38537054506950547 0.472779411259801"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="U1__0"/>
  <joint name="U1_r0" type="revolute"><parent link="ground"/><child link="U1__0"/><origin xyz="-0.3420201433256687 0.9396926207859084 0" rpy="0 0 0"/><axis xyz="0.5811613413278189 0.8137883602915751 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U1_r1" type="revolute"><parent link="U1__0"/><child link="lower1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.7139349000400297 0.5098516818050162 0.47994606057913375"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="U2__0"/>
  <joint name="U2_r0" type="revolute"><parent link="ground"/><child link="U2__0"/><origin xyz="-0.6427876096865394 0.766044443118978 0" rpy="0 0 0"/><axis xyz="0.9919299794199884 0.12678689178247637 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U2_r1" type="revolute"><parent link="U2__0"/><child link="lower2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.10765382303342541 0.8422404947763524 0.5282438862354899"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="U3__0"/>
  <joint name="U3_r0" type="revolute"><parent link="ground"/><child link="U3__0"/><origin xyz="-0.6427876096865395 -0.7660444431189779 0" rpy="0 0 0"/><axis xyz="-0.9815305084154881 0.1913056743790776 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U3_r1" type="revolute"><parent link="U3__0"/><child link="lower3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.17142055193948028 -0.8795060682027684 0.4439415168321963"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="U4__0"/>
  <joint name="U4_r0" type="revolute"><parent link="ground"/><child link="U4__0"/><origin xyz="-0.34202014332566855 -0.9396926207859084 0" rpy="0 0 0"/><axis xyz="-0.49391046653085763 0.8695127664682507 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U4_r1" type="revolute"><parent link="U4__0"/><child link="lower4"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.7342730347991396 -0.4170900660282761 0.5356108542471764"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="U5__0"/>
  <joint name="U5_r0" type="revolute"><parent link="ground"/><child link="U5__0"/><origin xyz="0.984807753012208 -0.1736481776669304 0" rpy="0 0 0"/><axis xyz="0.4808097852076136 -0.8768249257683135 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="U5_r1" type="revolute"><parent link="U5__0"/><child link="lower5"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.7857592382496977 0.43087362079344316 0.44376834318099223"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P0" type="prismatic"><parent link="lower0"/><child link="upper0"/><origin xyz="-0.29530349579626913 0.1436077717518565 0.6120275005365675" rpy="0 0 0"/><axis xyz="-0.4251700696407362 0.20676262619935837 0.8811808147530427"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P1" type="prismatic"><parent link="lower1"/><child link="upper1"/><origin xyz="0.2736894573636352 -0.19545343717099106 0.6147539135649805" rpy="0 0 0"/><axis xyz="0.39057451766709417 -0.278926096331172 0.8772979989345527"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P2" type="prismatic"><parent link="lower2"/><child link="upper2"/><origin xyz="0.04754161778126964 -0.3719466206985729 0.602726413028413" rpy="0 0 0"/><axis xyz="0.0669744004388938 -0.5239809472023041 0.8490926902610968"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P3" type="prismatic"><parent link="lower3"/><child link="upper3"/><origin xyz="0.056609834591025754 0.29044762999211404 0.597273586971587" rpy="0 0 0"/><axis xyz="0.08492853126245395 0.43574214272304856 0.8960557625687862"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P4" type="prismatic"><parent link="lower4"/><child link="upper4"/><origin xyz="0.32276187801499956 0.18333884894671648 0.5852460864350194" rpy="0 0 0"/><axis xyz="0.46572047562688523 0.264543806900214 0.8444649269286499"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="P5" type="prismatic"><parent link="lower5"/><child link="upper5"/><origin xyz="-0.25529929195466083 -0.13999419282112321 0.5879724994634324" rpy="0 0 0"/><axis xyz="-0.389107144568001 -0.21336816176679144 0.89614153881538"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S0__0"/>
  <joint name="S0_rx" type="revolute"><parent link="upper0"/><child link="S0__0"/><origin xyz="-0.2953034957962692 0.14360777175185652 0.6120275005365675" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S0__1"/>
  <joint name="S0_ry" type="revolute"><parent link="S0__0"/><child link="S0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="S0_rz" type="revolute"><parent link="S0__1"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="S1" type="spherical"><predecessor link="upper1"><origin xyz="0.2736894573636352 -0.19545343717099095 0.6147539135649805" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.188841990018068 0.08792202527328308 0.005452826056826066" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S2" type="spherical"><predecessor link="upper2"><origin xyz="0.04754161778126964 -0.3719466206985729 0.602726413028413" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.9419051355436698 -0.4387125194488112 -0.01860217501630901" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S3" type="spherical"><predecessor link="upper3"><origin xyz="0.056609834591025754 0.29044762999211404 0.597273586971587" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.9237687019241576 -0.6460129043053932 -0.02950782712996114" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S4" type="spherical"><predecessor link="upper4"><origin xyz="0.32276187801499956 0.18333884894671648 0.5852460864350194" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.09069714871533913 -1.033878644063119 -0.05356282820309621" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S5" type="spherical"><predecessor link="upper5"><origin xyz="-0.2552992919546608 -0.1399941928211232 0.5879724994634324" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="0.08000840768321671 -0.9145002844798201 -0.04811000214627015" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
