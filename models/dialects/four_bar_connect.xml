<!-- A four-bar closed by an MJCF <connect> equality (a ball joint), with a second
     top-level body pinned to the world by an equality that names no body2.
     URDF+ equivalent: four_bar_connect.urdf. -->
<mujoco model="four_bar_connect">
  <worldbody>
    <body name="crank">
      <joint name="crank_pin" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0 1 0" size="0.05"/>
      <body name="coupler" pos="0 1 0">
        <joint name="coupler_pin" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 2.2 0.8 0" size="0.05"/>
      </body>
    </body>
    <body name="rocker" pos="3 0 0">
      <joint name="rocker_pin" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 -0.8 1.8 0" size="0.05"/>
    </body>
    <body name="pendulum" pos="0 -2 0">
      <freejoint name="pendulum_free"/>
      <geom type="capsule" fromto="0 0 0 0 -1 0" size="0.05"/>
    </body>
  </worldbody>
  <equality>
    <connect name="coupler_rocker" body1="coupler" body2="rocker" anchor="2.2 0.8 0"/>
    <connect name="pendulum_pivot" body1="pendulum" anchor="0 0 0"/>
  </equality>
  <actuator>
    <motor name="drive" joint="crank_pin"/>
  </actuator>
</mujoco>
