<robot name="delta" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="5" gross_freedom="39" gruebler_mobility="9" net_freedom="9" idle="6" mobility="3" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="arm0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod0a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod0b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="arm1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod1a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod1b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="arm2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod2a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rod2b"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="A0" type="revolute"><parent link="ground"/><child link="arm0"/><origin xyz="1.0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A1" type="revolute"><parent link="ground"/><child link="arm1"/><origin xyz="-0.4999999999999998 0.8660254037844387 0" rpy="0 0 0"/><axis xyz="-0.8660254037844388 -0.49999999999999983 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A2" type="revolute"><parent link="ground"/><child link="arm2"/><origin xyz="-0.5000000000000004 -0.8660254037844384 0" rpy="0 0 0"/><axis xyz="0.8660254037844384 -0.5000000000000004 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E0a__0"/>
  <joint name="E0a_rx" type="revolute"><parent link="arm0"/><child link="E0a__0"/><origin xyz="0.9758764811413039 0.15 -0.21832336923762063" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E0a__1"/>
  <joint name="E0a_ry" type="revolute"><parent link="E0a__0"/><child link="E0a__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E0a_rz" type="revolute"><parent link="E0a__1"/><child link="rod0a"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E0b__0"/>
  <joint name="E0b_rx" type="revolute"><parent link="arm0"/><child link="E0b__0"/><origin xyz="0.9758764811413039 -0.15 -0.21832336923762063" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E0b__1"/>
  <joint name="E0b_ry" type="revolute"><parent link="E0b__0"/><child link="E0b__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E0b_rz" type="revolute"><parent link="E0b__1"/><child link="rod0b"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E1a__0"/>
  <joint name="E1a_rx" type="revolute"><parent link="arm1"/><child link="E1a__0"/><origin xyz="-0.572540762155265 0.6916696894571276 -0.46507001231744544" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E1a__1"/>
  <joint name="E1a_ry" type="revolute"><parent link="E1a__0"/><child link="E1a__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E1a_rz" type="revolute"><parent link="E1a__1"/><child link="rod1a"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E1b__0"/>
  <joint name="E1b_rx" type="revolute"><parent link="arm1"/><child link="E1b__0"/><origin xyz="-0.31273314101993344 0.8416696894571275 -0.46507001231744544" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E1b__1"/>
  <joint name="E1b_ry" type="revolute"><parent link="E1b__0"/><child link="E1b__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E1b_rz" type="revolute"><parent link="E1b__1"/><child link="rod1b"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E2a__0"/>
  <joint name="E2a_rx" type="revolute"><parent link="arm2"/><child link="E2a__0"/><origin xyz="-0.34131393574484736 -0.8911730780413736 -0.3343880115085254" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E2a__1"/>
  <joint name="E2a_ry" type="revolute"><parent link="E2a__0"/><child link="E2a__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E2a_rz" type="revolute"><parent link="E2a__1"/><child link="rod2a"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E2b__0"/>
  <joint name="E2b_rx" type="revolute"><parent link="arm2"/><child link="E2b__0"/><origin xyz="-0.6011215568801789 -0.7411730780413737 -0.3343880115085254" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="E2b__1"/>
  <joint name="E2b_ry" type="revolute"><parent link="E2b__0"/><child link="E2b__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E2b_rz" type="revolute"><parent link="E2b__1"/><child link="rod2b"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="B0a__0"/>
  <joint name="B0a_rx" type="revolute"><parent link="rod0a"/><child link="B0a__0"/><origin xyz="-1.525876481141304 -0.1 -1.5816766307623795" rpy="0 0 0"/><axis xyz="1.0 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <link name="B0a__1"/>
  <joint name="B0a_ry" type="revolute"><parent link="B0a__0"/><child link="B0a__1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1.0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="B0a_rz" type="revolute"><parent link="B0a__1"/><child link="platform"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="B0b" type="spherical"><predecessor link="rod0b"><origin xyz="-1.525876481141304 -0.1 -1.5816766307623795" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="0 -0.3 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="B1a" type="spherical"><predecessor link="rod1a"><origin xyz="0.942636951587599 -1.4728874721062346 -1.3349299876825547" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.5799038105676657 0.03480762113533166 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="B1b" type="spherical"><predecessor link="rod1b"><origin xyz="0.9426369515875991 -1.4728874721062346 -1.3349299876825547" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.3200961894323341 0.1848076211353316 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="B2a" type="spherical"><predecessor link="rod2a"><origin xyz="0.9712177463125135 1.3223908606904804 -1.4656119884914747" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.3200961894323343 -0.48480762113533155 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="B2b" type="spherical"><predecessor link="rod2b"><origin xyz="0.9712177463125135 1.3223908606904806 -1.4656119884914747" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.5799038105676658 -0.3348076211353314 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
