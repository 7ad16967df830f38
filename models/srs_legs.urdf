<robot name="srs_legs" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="5" gross_freedom="42" gruebler_mobility="12" net_freedom="12" idle="6" mobility="6" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank3"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank4"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh5"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shank5"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="SB0__0"/>
  <joint name="SB0_rx" type="revolute"><parent link="ground"/><child link="SB0__0"/><origin xyz="0.984807753012208 0.17364817766693033 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB0__1"/>
  <joint name="SB0_ry" type="revolute"><parent link="SB0__0"/><child link="SB0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB0_rz" type="revolute"><parent link="SB0__1"/><child link="thigh0"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB1__0"/>
  <joint name="SB1_rx" type="revolute"><parent link="ground"/><child link="SB1__0"/><origin xyz="-0.3420201433256687 0.9396926207859084 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB1__1"/>
  <joint name="SB1_ry" type="revolute"><parent link="SB1__0"/><child link="SB1__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB1_rz" type="revolute"><parent link="SB1__1"/><child link="thigh1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB2__0"/>
  <joint name="SB2_rx" type="revolute"><parent link="ground"/><child link="SB2__0"/><origin xyz="-0.6427876096865394 0.766044443118978 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB2__1"/>
  <joint name="SB2_ry" type="revolute"><parent link="SB2__0"/><child link="SB2__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB2_rz" type="revolute"><parent link="SB2__1"/><child link="thigh2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB3__0"/>
  <joint name="SB3_rx" type="revolute"><parent link="ground"/><child link="SB3__0"/><origin xyz="-0.6427876096865395 -0.7660444431189779 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB3__1"/>
  <joint name="SB3_ry" type="revolute"><parent link="SB3__0"/><child link="SB3__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB3_rz" type="revolute"><parent link="SB3__1"/><child link="thigh3"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB4__0"/>
  <joint name="SB4_rx" type="revolute"><parent link="ground"/><child link="SB4__0"/><origin xyz="-0.34202014332566855 -0.9396926207859084 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB4__1"/>
  <joint name="SB4_ry" type="revolute"><parent link="SB4__0"/><child link="SB4__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB4_rz" type="revolute"><parent link="SB4__1"/><child link="thigh4"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB5__0"/>
  <joint name="SB5_rx" type="revolute"><parent link="ground"/><child link="SB5__0"/><origin xyz="0.984807753012208 -0.1736481776669304 0" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="SB5__1"/>
  <joint name="SB5_ry" type="revolute"><parent link="SB5__0"/><child link="SB5__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="SB5_rz" type="revolute"><parent link="SB5__1"/><child link="thigh5"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R0" type="revolute"><parent link="thigh0"/><child link="shank0"/><origin xyz="-0.4265037688676393 -0.1261819395901402 0.6120275005365675" rpy="0 0 0"/><axis xyz="0.7924450588410962 -0.38537054506950547 0.472779411259801"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R1" type="revolute"><parent link="thigh1"/><child link="shank1"/><origin xyz="0.44803785976198085 0.048683070916481386 0.6147539135649805" rpy="0 0 0"/><axis xyz="-0.7139349000400297 0.5098516818050162 0.47994606057913375"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R2" type="revolute"><parent link="thigh2"/><child link="shank2"/><origin xyz="0.3451206116072661 -0.33391055316383 0.602726413028413" rpy="0 0 0"/><axis xyz="-0.10765382303342541 0.8422404947763524 0.5282438862354899"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R3" type="revolute"><parent link="thigh3"/><child link="shank3"/><origin xyz="-0.23784931793362063 0.3478393323058373 0.597273586971587" rpy="0 0 0"/><axis xyz="-0.17142055193948028 -0.8795060682027684 0.4439415168321963"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R4" type="revolute"><parent link="thigh4"/><child link="shank4"/><origin xyz="0.17458873805574227 0.44419267888719166 0.5852460864350194" rpy="0 0 0"/><axis xyz="-0.7342730347991396 -0.4170900660282761 0.5356108542471764"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="R5" type="revolute"><parent link="thigh5"/><child link="shank5"/><origin xyz="-0.11105635639237676 -0.4030416705516172 0.5879724994634324" rpy="0 0 0"/><axis xyz="0.7857592382496977 0.43087362079344316 0.44376834318099223"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S0__0"/>
  <joint name="S0_rx" type="revolute"><parent link="shank0"/><child link="S0__0"/><origin xyz="-0.16410322272489902 0.4133974830938532 0.6120275005365675" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="S0__1"/>
  <joint name="S0_ry" type="revolute"><parent link="S0__0"/><child link="S0__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="S0_rz" type="revolute"><parent link="S0__1"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="S1" type="spherical"><predecessor link="shank1"><origin xyz="0.09934105496528953 -0.4395899452584634 0.6147539135649805" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.188841990018068 0.08792202527328308 0.005452826056826066" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S2" type="spherical"><predecessor link="shank2"><origin xyz="-0.2500373760447268 -0.40998268823331585 0.602726413028413" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.9419051355436698 -0.4387125194488112 -0.01860217501630901" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S3" type="spherical"><predecessor link="shank3"><origin xyz="0.35106898711567214 0.23305592767839078 0.597273586971587" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.9237687019241576 -0.6460129043053932 -0.02950782712996114" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S4" type="spherical"><predecessor link="shank4"><origin xyz="0.47093501797425685 -0.0775149809937587 0.5852460864350194" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.09069714871533913 -1.033878644063119 -0.05356282820309621" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="S5" type="spherical"><predecessor link="shank5"><origin xyz="-0.39954222751694485 0.12305328490937084 0.5879724994634324" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="0.08000840768321671 -0.9145002844798201 -0.04811000214627015" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
