<?xml version="1.0"?>
<!-- URDF+ equivalent of four_bar_connect.xml. -->
<robot name="four_bar_connect">
  <link name="ground"/>
  <link name="crank"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="coupler"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rocker"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="pendulum"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="crank_pin" type="revolute" independent="true"><parent link="ground"/><child link="crank"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="coupler_pin" type="revolute"><parent link="crank"/><child link="coupler"/><origin xyz="0 1 0"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="rocker_pin" type="revolute"><parent link="ground"/><child link="rocker"/><origin xyz="3 0 0"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="pendulum_free" type="floating"><parent link="ground"/><child link="pendulum"/><origin xyz="0 -2 0"/></joint>
  <loop name="coupler_rocker" type="spherical"><predecessor link="coupler"><origin xyz="2.2 0.8 0"/></predecessor><successor link="rocker"/></loop>
  <loop name="pendulum_pivot" type="spherical"><predecessor link="pendulum"/><successor link="ground"/></loop>
</robot>
