<robot name="rrr3_planar" xmlns:mechscrew="urn:mechscrew">
  <mechscrew:expect lambda="6" loops="2" gross_freedom="9" gruebler_mobility="-3" net_freedom="3" idle="0" mobility="3" redundant_constraints="6" singular="false"/>
  <mechscrew:expect lambda="3" loops="2" gross_freedom="9" gruebler_mobility="3" net_freedom="3" idle="0" mobility="3" redundant_constraints="0" singular="false"/>
  <link name="ground"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="platform"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="proximal0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="distal0"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="proximal1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="distal1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="proximal2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="distal2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="A0" type="revolute"><parent link="ground"/><child link="proximal0"/><origin xyz="1.2246467991473532e-16 2.0 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A1" type="revolute"><parent link="ground"/><child link="proximal1"/><origin xyz="-1.7320508075688772 -1.0000000000000002 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="A2" type="revolute"><parent link="ground"/><child link="proximal2"/><origin xyz="1.7320508075688767 -1.0000000000000009 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E0" type="revolute"><parent link="proximal0"/><child link="distal0"/><origin xyz="0.6065574975222942 -0.6477525059020037 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E1" type="revolute"><parent link="proximal1"/><child link="distal1"/><origin xyz="0.4134278627751016 0.9523579025719534 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="E2" type="revolute"><parent link="proximal2"/><child link="distal2"/><origin xyz="-0.9788386529748363 0.06526701242759869 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="B0" type="revolute"><parent link="distal0"/><child link="platform"/><origin xyz="-0.5933815863557594 -0.6598436175918923 0" rpy="0 0 0"/><axis xyz="0 0 1.0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <loop name="B1" type="revolute"><predecessor link="distal1"><origin xyz="1.0356007232342868 -0.0737517074152228 0" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="-0.2961981327260238 -0.8137976813493737 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
  <loop name="B2" type="revolute"><predecessor link="distal2"><origin xyz="-0.18336584420108637 0.9637229159095675 0" rpy="0 0 0"/></predecessor><successor link="platform"><origin xyz="0.5566703992264193 -0.6634139481689387 0" rpy="0 0 0"/></successor><axis xyz="0 0 1.0"/></loop>
</robot>
